/** \file pcl_simplex_flying_edges.cpp
 *  \brief VTK's iso-surface of a volume image (vtkFlyingEdges3D), the reference of
 *         scripts/bench_volume.sh: the same reader and voxels as pcl_simplex_volume, the triangles
 *         written atomically, and their count, connected pieces and time printed; pcl_tools style. */
#include "tool_io.h"

#include <pcl_simplex/volume/volume_reader.h>

#include <pcl/console/print.h>
#include <pcl/io/vtk_lib_io.h>

#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace pcl::console;

namespace {

void
printHelp(const char* name)
{
  print_error("Syntax is: %s input.{nhdr,nrrd,mhd,mha,vti} output.{ply,vtk,obj} -iso V\n", name);
  print_info("  Extracts the iso-surface at V with vtkFlyingEdges3D (VTK's defaults) and prints one line:\n"
             "  points N triangles M pieces P largest L time_ms T: the connected pieces (vtkPolyDataConnectivityFilter),\n"
             "  the triangles of the largest one, the filter's wall time (best of 3 runs).\n");
  print_info("  Exit codes: 0 ok, 1 bad arguments, unreadable input or output, 2 empty surface.\n");
}

/** The core's image as VTK image data (float scalars, the same geometry). */
vtkSmartPointer<vtkImageData>
toVtk(const pcl_simplex::VolumeImage& image)
{
  auto data = vtkSmartPointer<vtkImageData>::New();
  const auto& d = image.dims();
  data->SetDimensions(d[0], d[1], d[2]);
  data->SetSpacing(image.spacing().x, image.spacing().y, image.spacing().z);
  data->SetOrigin(image.origin().x, image.origin().y, image.origin().z);
  auto values = vtkSmartPointer<vtkFloatArray>::New();
  values->SetNumberOfTuples(static_cast<vtkIdType>(image.size()));
  std::copy(image.values().begin(), image.values().end(), values->GetPointer(0));
  data->GetPointData()->SetScalars(values);
  return data;
}

} // namespace

int
main(int argc, char** argv)
{
  std::vector<std::string> positional;
  std::string iso_text;
  bool have_iso = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      printHelp(argv[0]);
      return 0;
    }
    if (arg == "-iso") {
      if (i + 1 >= argc) {
        print_error("option -iso needs a value\n");
        return 1;
      }
      iso_text = argv[++i];
      have_iso = true;
    }
    else if (arg.size() > 1 && arg[0] == '-') {
      print_error("unknown option '%s' (use -h)\n", arg.c_str());
      return 1;
    }
    else
      positional.push_back(arg);
  }
  if (positional.size() != 2 || !have_iso) {
    print_error("Expected input, output and -iso V (see -h)\n");
    return 1;
  }
  char* end = nullptr;
  errno = 0;
  const double iso = std::strtod(iso_text.c_str(), &end);
  if (iso_text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(iso)) {
    print_error("option -iso: cannot read '%s' as a number\n", iso_text.c_str());
    return 1;
  }
  const std::string ext = pcl_simplex::tools::extension(positional[1]);
  if (ext != ".ply" && ext != ".vtk" && ext != ".obj") {
    print_error("Output must be .ply, .vtk or .obj, got '%s'\n", positional[1].c_str());
    return 1;
  }
  pcl_simplex::VolumeImage image;
  try {
    image = pcl_simplex::volume::readVolume(positional[0]);
  } catch (const std::exception& e) {
    print_error("Cannot read the volume: %s\n", e.what());
    return 1;
  }
  const vtkSmartPointer<vtkImageData> data = toVtk(image);
  vtkSmartPointer<vtkPolyData> surface;
  double best_ms = 0.0;
  for (int run = 0; run < 3; ++run) {
    auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
    fe->SetInputData(data);
    fe->SetValue(0, iso);
    const auto t0 = std::chrono::steady_clock::now();
    fe->Update();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (run == 0 || ms < best_ms)
      best_ms = ms;
    surface = fe->GetOutput();
  }
  if (surface->GetNumberOfPolys() == 0) {
    print_error("No iso-surface at %g in %s\n", iso, positional[0].c_str());
    return 2;
  }
  auto pieces = vtkSmartPointer<vtkPolyDataConnectivityFilter>::New();
  pieces->SetInputData(surface);
  pieces->SetExtractionModeToAllRegions();
  pieces->Update();
  pcl::PolygonMesh mesh;
  pcl::io::vtk2mesh(surface, mesh);
  if (!pcl_simplex::tools::saveMeshAtomically(positional[1], mesh))
    return 1;
  vtkIdType largest = 0;
  vtkIdTypeArray* sizes = pieces->GetRegionSizes();
  for (vtkIdType i = 0; sizes != nullptr && i < sizes->GetNumberOfTuples(); ++i)
    largest = std::max(largest, sizes->GetValue(i));
  print_info("points %lld triangles %lld pieces %d largest %lld time_ms %.2f\n",
             static_cast<long long>(surface->GetNumberOfPoints()), static_cast<long long>(surface->GetNumberOfPolys()),
             pieces->GetNumberOfExtractedRegions(), static_cast<long long>(largest), best_ms);
  return 0;
}
