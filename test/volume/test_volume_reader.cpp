// readVolume() (volume/volume_reader.h): the shared CT and MR heads against their raw bytes, VTK
// XML image data written here, and broken copies of each format written into a temporary folder.
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/volume/volume_reader.h>

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataWriter.h>

#include "temp_folder.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace pcl_simplex;
namespace fs = std::filesystem;

namespace {

const fs::path kData = PCL_SIMPLEX_SHARED_DATA_DIR;
const fs::path kCt = kData / "ct_headsq_quarter";
const fs::path kMr = kData / "mr_head_small";

std::vector<char>
bytesOf(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/** Write `to` as the text of `from` with its first `old` replaced. */
void
editedCopy(const fs::path& from, const fs::path& to, const std::string& old, const std::string& replacement)
{
  const std::vector<char> bytes = bytesOf(from);
  std::string text(bytes.begin(), bytes.end());
  text.replace(text.find(old), old.size(), replacement);
  std::ofstream(to, std::ios::binary) << text;
}

void
writeText(const fs::path& p, const std::string& text)
{
  std::ofstream(p, std::ios::binary) << text;
}

/** Copies of the shared folders in a temporary one. */
class VolumeReader : public TempFolder
{
protected:
  /** Copy a shared folder's files into dir_/name. */
  fs::path copyOf(const fs::path& folder, const std::string& name)
  {
    const fs::path to = dir_ / name;
    fs::create_directories(to);
    for (const auto& e : fs::directory_iterator(folder))
      fs::copy_file(e.path(), to / e.path().filename());
    return to;
  }
};

/** The tests on the shared CT and MR heads (skipped when the shared data is not there). */
class SharedVolume : public VolumeReader
{
protected:
  void SetUp() override
  {
    VolumeReader::SetUp();
    if (!fs::exists(kCt / "quarter.nhdr") || !fs::exists(kMr / "HeadMRVolume.mhd"))
      GTEST_SKIP() << "shared data not found in " << kData;
  }
};

/** readVolume(path) throws InvalidInputError naming the path and containing `reason`. */
void
expectError(const fs::path& path, const std::string& reason)
{
  try {
    (void)volume::readVolume(path.string());
    ADD_FAILURE() << "no error reading " << path;
  } catch (const InvalidInputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

std::int16_t
int16At(const std::vector<char>& bytes, std::size_t i)
{
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[2 * i])) |
                                   static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[2 * i + 1])) << 8);
}

} // namespace

TEST_F(SharedVolume, CtHeadFromNrrdWithDetachedSlices)
{
  const VolumeImage image = volume::readVolume((kCt / "quarter.nhdr").string());
  ASSERT_EQ(image.dims(), (std::array<int, 3>{64, 64, 93}));
  EXPECT_DOUBLE_EQ(image.spacing().x, 3.2);
  EXPECT_DOUBLE_EQ(image.spacing().y, 3.2);
  EXPECT_DOUBLE_EQ(image.spacing().z, 1.5);
  // Every voxel equals its int16 little-endian sample in quarter.<k+1>; vtkNrrdReader reads the
  // "3D-left-handed" space with the first file row at the top (row j of the image is file row 63 - j).
  for (int k = 0; k < 93; ++k) {
    const std::vector<char> slice = bytesOf(kCt / ("quarter." + std::to_string(k + 1)));
    ASSERT_EQ(slice.size(), 64u * 64u * 2u);
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i)
        ASSERT_EQ(image.value(i, j, k), int16At(slice, static_cast<std::size_t>(i + 64 * (63 - j))))
          << i << " " << j << " " << k;
  }
}

TEST_F(SharedVolume, MrHeadFromMetaImage)
{
  const VolumeImage image = volume::readVolume((kMr / "HeadMRVolume.mhd").string());
  ASSERT_EQ(image.dims(), (std::array<int, 3>{48, 62, 42}));
  EXPECT_DOUBLE_EQ(image.spacing().x, 4.0);
  const std::vector<char> raw = bytesOf(kMr / "HeadMRVolume.raw");
  ASSERT_EQ(raw.size(), image.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    ASSERT_EQ(image.values()[i], static_cast<float>(static_cast<unsigned char>(raw[i]))) << i;
}

TEST_F(VolumeReader, VtkXmlImageDataWithAnOffsetExtent)
{
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetExtent(2, 6, -1, 3, 4, 7); // 5 x 5 x 4 voxels, not starting at 0
  data->SetSpacing(0.5, 0.75, 2.0);
  data->SetOrigin(10.0, -4.0, 1.0);
  auto values = vtkSmartPointer<vtkFloatArray>::New();
  values->SetName("density");
  values->SetNumberOfTuples(5 * 5 * 4);
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
    values->SetValue(i, 0.25f * static_cast<float>(i) - 3.0f);
  data->GetPointData()->SetScalars(values);
  const fs::path path = dir_ / "grid.vti";
  auto writer = vtkSmartPointer<vtkXMLImageDataWriter>::New();
  writer->SetInputData(data);
  writer->SetFileName(path.c_str());
  ASSERT_EQ(writer->Write(), 1);

  const VolumeImage image = volume::readVolume(path.string());
  ASSERT_EQ(image.dims(), (std::array<int, 3>{5, 5, 4}));
  // Voxel (0, 0, 0) is VTK's (2, -1, 4): origin + extent start x spacing.
  EXPECT_DOUBLE_EQ(image.origin().x, 10.0 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(image.origin().y, -4.0 - 1 * 0.75);
  EXPECT_DOUBLE_EQ(image.origin().z, 1.0 + 4 * 2.0);
  for (std::size_t i = 0; i < image.size(); ++i)
    ASSERT_EQ(image.values()[i], 0.25f * static_cast<float>(i) - 3.0f);

  // Cut short: VTK's XML parser reports it.
  const std::vector<char> bytes = bytesOf(path);
  const fs::path cut = dir_ / "cut.vti";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  expectError(cut, "VTK cannot read");

  // Three components per voxel: not a scalar image.
  auto rgb = vtkSmartPointer<vtkFloatArray>::New();
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(5 * 5 * 4);
  rgb->Fill(1.0);
  data->GetPointData()->SetScalars(rgb);
  const fs::path vector_path = dir_ / "vector.vti";
  writer->SetFileName(vector_path.c_str());
  ASSERT_EQ(writer->Write(), 1);
  expectError(vector_path, "3 components");
}

TEST_F(SharedVolume, MissingSlice)
{
  const fs::path ct = copyOf(kCt, "ct");
  fs::remove(ct / "quarter.50");
  expectError(ct / "quarter.nhdr", "quarter.50 is missing");
}

TEST_F(SharedVolume, ShortSlice)
{
  const fs::path ct = copyOf(kCt, "ct");
  fs::resize_file(ct / "quarter.40", 8000);
  expectError(ct / "quarter.nhdr", "quarter.40 has 8000 bytes, the header describes 8192");
}

TEST_F(SharedVolume, NrrdHeaderThatDoesNotMatchItsSlices)
{
  const fs::path ct = copyOf(kCt, "ct");
  // 64 x 64 x 93 shorts in 93 files, but the header says int (4 bytes): every slice is too short.
  editedCopy(ct / "quarter.nhdr", ct / "quarter.nhdr", "type: short", "type: int");
  expectError(ct / "quarter.nhdr", "has 8192 bytes, the header describes 16384");
}

TEST_F(SharedVolume, TruncatedRawFile)
{
  const fs::path mr = copyOf(kMr, "mr");
  fs::resize_file(mr / "HeadMRVolume.raw", 100000);
  expectError(mr / "HeadMRVolume.mhd", "has 100000 bytes, the header describes 124992");
}

TEST_F(SharedVolume, MetaImageHeaderThatDoesNotMatchItsData)
{
  const fs::path mr = copyOf(kMr, "mr");
  const fs::path header = mr / "HeadMRVolume.mhd";
  // Fewer voxels than the raw file holds: more bytes than the header describes.
  editedCopy(header, mr / "fewer.mhd", "DimSize = 48 62 42", "DimSize = 48 62 40");
  expectError(mr / "fewer.mhd", "more than the 119040 the header describes");
  // 16-bit samples announced for 8-bit data.
  editedCopy(header, mr / "wider.mhd", "MET_UCHAR", "MET_SHORT");
  expectError(mr / "wider.mhd", "has 124992 bytes, the header describes 249984");
  // A data file that is not there.
  editedCopy(header, mr / "elsewhere.mhd", "HeadMRVolume.raw", "nothing.raw");
  expectError(mr / "elsewhere.mhd", "nothing.raw is missing");
}

TEST_F(SharedVolume, AttachedDataAfterTheHeader)
{
  // The MR head as one .mha file (LOCAL data) and one .nrrd file (attached data).
  const std::vector<char> raw = bytesOf(kMr / "HeadMRVolume.raw");
  const std::string mha_header = "NDims = 3\nDimSize = 48 62 42\nElementSpacing = 4 4 4\nElementType = MET_UCHAR\n"
                                 "ElementByteOrderMSB = False\nElementDataFile = LOCAL\n";
  const std::string nrrd_header = "NRRD0004\ndimension: 3\nsizes: 48 62 42\nspacings: 4 4 4\ntype: uchar\n"
                                  "encoding: raw\n\n";
  for (const auto& [name, header] : {std::pair<std::string, std::string>{"head.mha", mha_header},
                                     std::pair<std::string, std::string>{"head.nrrd", nrrd_header}}) {
    const fs::path p = dir_ / name;
    {
      std::ofstream out(p, std::ios::binary);
      out << header;
      out.write(raw.data(), static_cast<std::streamsize>(raw.size()));
    }
    const VolumeImage image = volume::readVolume(p.string());
    ASSERT_EQ(image.size(), raw.size()) << name;
    // Values (in VTK's row order); the sum does not depend on it.
    double sum = 0.0, expected = 0.0;
    for (float v : image.values())
      sum += v;
    for (char c : raw)
      expected += static_cast<unsigned char>(c);
    EXPECT_EQ(sum, expected) << name;
    // Cut 10 bytes short.
    fs::resize_file(p, fs::file_size(p) - 10);
    expectError(p, "the header describes");
  }
}

TEST_F(VolumeReader, UnknownExtensionAndMissingOrForeignFiles)
{
  writeText(dir_ / "head.dcm", "not a volume");
  expectError(dir_ / "head.dcm", "unknown volume format '.dcm'");
  expectError(dir_ / "absent.nhdr", "no such file");
  writeText(dir_ / "fake.nhdr", "P3\n2 2\n255\n");
  expectError(dir_ / "fake.nhdr", "not a NRRD file");
  writeText(dir_ / "fake.mhd", "hello world\n");
  expectError(dir_ / "fake.mhd", "not a MetaImage header");
  writeText(dir_ / "fake.vti", "<VTKFile type=\"PolyData\"></VTKFile>\n");
  expectError(dir_ / "fake.vti", "");
  EXPECT_TRUE(volume::isVolumeFile("a/b/HEAD.NHDR"));
  EXPECT_FALSE(volume::isVolumeFile("a/b/head.ply"));
}
