#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/volume/volume_reader.h>

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMetaImageReader.h>
#include <vtkNrrdReader.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkmetaio/metaImage.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace volume {

namespace {

namespace fs = std::filesystem;

std::string
lowerExtension(const std::string& path)
{
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

[[noreturn]] void
fail(const std::string& path, const std::string& reason)
{
  throw InvalidInputError(path + ": " + reason);
}

/** Collects the messages of VTK's error events (vtkErrorMacro), which would otherwise only be printed. */
class ErrorCollector : public vtkCommand
{
public:
  static ErrorCollector* New() { return new ErrorCollector; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    std::string text = data != nullptr ? static_cast<const char*>(data) : "unknown error";
    // "ERROR: In file.cxx, line N\nvtkClass (0x...): message": keep the message.
    const auto colon = text.find("): ");
    if (colon != std::string::npos)
      text = text.substr(colon + 3);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
      text.pop_back();
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

/** vtkNrrdReader with its list of data files and encoding visible (protected in VTK). */
class InspectableNrrdReader : public vtkNrrdReader
{
public:
  static InspectableNrrdReader* New();
  vtkTypeMacro(InspectableNrrdReader, vtkNrrdReader)
  std::vector<std::string> dataFiles() const
  {
    std::vector<std::string> files;
    for (vtkIdType i = 0; DataFiles != nullptr && i < DataFiles->GetNumberOfValues(); ++i)
      files.push_back(DataFiles->GetValue(i));
    return files;
  }
  bool rawEncoding() const { return Encoding == ENCODING_RAW; }

protected:
  InspectableNrrdReader() = default;
  ~InspectableNrrdReader() override = default;
};
vtkStandardNewMacro(InspectableNrrdReader);

/** The header describes `bytes` bytes of data at `offset` in `file`: it must hold exactly that. */
void
checkDataFile(const std::string& path, const std::string& file, std::uintmax_t offset, std::uintmax_t bytes)
{
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    fail(path, "data file " + file + " is missing");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec)
    fail(path, "cannot read the size of data file " + file);
  const std::uintmax_t expected = offset + bytes;
  if (size < expected)
    fail(path, "data file " + file + " has " + std::to_string(size) + " bytes, the header describes " +
                 std::to_string(expected) + " (truncated, or a header that does not match its data)");
  if (size > expected)
    fail(path, "data file " + file + " has " + std::to_string(size) + " bytes, more than the " +
                 std::to_string(expected) + " the header describes (a header that does not match its data)");
}

std::uintmax_t
voxelBytes(const int extent[6], int components, int scalar_type)
{
  std::uintmax_t n = static_cast<std::uintmax_t>(std::max(components, 1)) *
                     static_cast<std::uintmax_t>(vtkDataArray::GetDataTypeSize(scalar_type));
  for (int a = 0; a < 3; ++a)
    n *= static_cast<std::uintmax_t>(std::max(0, extent[2 * a + 1] - extent[2 * a] + 1));
  return n;
}

/** NRRD raw data: one file (detached, or the .nrrd itself after its header) or one per slice. */
void
checkNrrdData(const std::string& path, InspectableNrrdReader& reader)
{
  if (!reader.rawEncoding())
    return; // ascii / gzip: no size to check, VTK reports its errors
  const std::uintmax_t bytes =
    voxelBytes(reader.GetDataExtent(), reader.GetNumberOfScalarComponents(), reader.GetDataScalarType());
  const std::vector<std::string> files = reader.dataFiles();
  if (files.empty()) {
    checkDataFile(path, path, reader.GetHeaderSize(), bytes);
    return;
  }
  if (bytes % files.size() != 0)
    fail(path, std::to_string(files.size()) + " data files for " + std::to_string(bytes) + " bytes of data");
  for (const std::string& f : files)
    checkDataFile(path, f, 0, bytes / files.size());
}

/** Byte offset just after the line holding `key` (the start of LOCAL MetaImage data). */
std::uintmax_t
offsetAfterLine(const std::string& path, const std::string& key)
{
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uintmax_t offset = 0;
  while (std::getline(in, line)) {
    offset += line.size() + 1;
    if (line.compare(0, key.size(), key) == 0)
      return offset;
  }
  fail(path, "no " + key + " line in the MetaImage header");
}

/** MetaImage data: LOCAL (after the header) or one detached file; lists and patterns are not checked. */
void
checkMetaImageData(const std::string& path)
{
  vtkmetaio::MetaImage header;
  if (!header.Read(path.c_str(), false))
    fail(path, "the MetaImage header cannot be parsed");
  if (header.CompressedData())
    return; // compressed: MetaIO checks the stream
  const std::string name = header.ElementDataFileName();
  if (name.empty())
    fail(path, "the MetaImage header has no ElementDataFile");
  if (name == "LIST" || name.find('%') != std::string::npos)
    return;
  int element_bytes = 0;
  vtkmetaio::MET_SizeOfType(header.ElementType(), &element_bytes);
  if (element_bytes <= 0)
    fail(path, "unknown MetaImage ElementType");
  std::uintmax_t bytes = static_cast<std::uintmax_t>(std::max(1, header.ElementNumberOfChannels())) *
                        static_cast<std::uintmax_t>(element_bytes);
  for (int a = 0; a < header.NDims(); ++a)
    bytes *= static_cast<std::uintmax_t>(std::max(0, header.DimSize(a)));
  if (name == "LOCAL") {
    checkDataFile(path, path, offsetAfterLine(path, "ElementDataFile"), bytes);
    return;
  }
  const fs::path data = fs::path(name).is_absolute() ? fs::path(name) : fs::path(path).parent_path() / name;
  const int skip = header.HeaderSize(); // -1: the data is the end of the file
  if (skip < 0) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(data, ec);
    checkDataFile(path, data.string(), ec || size < bytes ? 0 : size - bytes, bytes);
  }
  else
    checkDataFile(path, data.string(), static_cast<std::uintmax_t>(skip), bytes);
}

VolumeImage
toVolumeImage(const std::string& path, vtkImageData* image)
{
  if (image == nullptr)
    fail(path, "VTK returned no image");
  vtkDataArray* scalars = image->GetPointData() != nullptr ? image->GetPointData()->GetScalars() : nullptr;
  if (scalars == nullptr)
    fail(path, "the image has no scalar values");
  if (scalars->GetNumberOfComponents() != 1)
    fail(path, "the image has " + std::to_string(scalars->GetNumberOfComponents()) +
                 " components per voxel, expected one scalar");
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  for (int r = 0; direction != nullptr && r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(direction->GetElement(r, c) - (r == c ? 1.0 : 0.0)) > 1e-9)
        fail(path, "the grid is rotated (direction matrix not the identity), only axis-aligned grids are supported");
  int extent[6];
  image->GetExtent(extent);
  const double* spacing = image->GetSpacing();
  const double* origin = image->GetOrigin();
  const std::array<int, 3> dims{extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, extent[5] - extent[4] + 1};
  const std::size_t n = static_cast<std::size_t>(std::max(0, dims[0])) * static_cast<std::size_t>(std::max(0, dims[1])) *
                        static_cast<std::size_t>(std::max(0, dims[2]));
  if (static_cast<std::size_t>(scalars->GetNumberOfTuples()) != n)
    fail(path, std::to_string(scalars->GetNumberOfTuples()) + " values for " + std::to_string(n) + " voxels");
  std::vector<float> values(n);
  for (std::size_t i = 0; i < n; ++i)
    values[i] = static_cast<float>(scalars->GetComponent(static_cast<vtkIdType>(i), 0));
  // VTK puts voxel (i, j, k) of the extent at origin + (i, j, k) spacing; ours start at the extent's corner.
  const Vec3 corner{origin[0] + extent[0] * spacing[0], origin[1] + extent[2] * spacing[1],
                    origin[2] + extent[4] * spacing[2]};
  try {
    return VolumeImage(dims, {spacing[0], spacing[1], spacing[2]}, corner, std::move(values));
  } catch (const InvalidInputError& e) {
    fail(path, e.what());
  }
}

/** Run the reader with its error events collected: header first, then the data check, then the data. */
template <class Reader, class Check>
VolumeImage
readWith(const std::string& path, vtkSmartPointer<Reader> reader, const Check& check_data)
{
  vtkSmartPointer<ErrorCollector> errors = vtkSmartPointer<ErrorCollector>::New();
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  if (!errors->messages.empty())
    fail(path, "VTK cannot read the header: " + errors->messages.front());
  check_data(*reader);
  reader->Update();
  if (!errors->messages.empty())
    fail(path, "VTK cannot read the data: " + errors->messages.front());
  return toVolumeImage(path, reader->GetOutput());
}

} // namespace

bool
isVolumeFile(const std::string& path)
{
  const std::string e = lowerExtension(path);
  return e == ".nhdr" || e == ".nrrd" || e == ".mhd" || e == ".mha" || e == ".vti";
}

VolumeImage
readVolume(const std::string& path)
{
  const std::string ext = lowerExtension(path);
  if (!isVolumeFile(path))
    fail(path, "unknown volume format '" + ext + "' (expected .nhdr, .nrrd, .mhd, .mha or .vti)");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    fail(path, "no such file");
  if (!std::ifstream(path, std::ios::binary).good())
    fail(path, "cannot open the file");
  if (ext == ".nhdr" || ext == ".nrrd") {
    auto reader = vtkSmartPointer<InspectableNrrdReader>::New();
    if (reader->CanReadFile(path.c_str()) == 0)
      fail(path, "not a NRRD file (no NRRD magic line)");
    return readWith(path, reader, [&](InspectableNrrdReader& r) { checkNrrdData(path, r); });
  }
  if (ext == ".mhd" || ext == ".mha") {
    auto reader = vtkSmartPointer<vtkMetaImageReader>::New();
    if (reader->CanReadFile(path.c_str()) == 0)
      fail(path, "not a MetaImage header");
    return readWith(path, reader, [&](vtkMetaImageReader&) { checkMetaImageData(path); });
  }
  auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
  if (reader->CanReadFile(path.c_str()) == 0)
    fail(path, "not a VTK XML image data file");
  return readWith(path, reader, [](vtkXMLImageDataReader&) {});
}

} // namespace volume
} // namespace pcl_simplex
