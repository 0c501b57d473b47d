#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/image_cut.h>
#include <pcl_simplex/core/triangulation.h>

#include <cmath>

namespace pcl_simplex {

namespace {

/** The face's polygon faces out of the box through one of its faces within `distance` of it. */
bool
facesOutOfTheBox(const SimplexMesh& mesh, FaceId f, const Vec3& p, const Bounds& box, double distance)
{
  const std::vector<VertexId> v = mesh.faceVertices(f);
  Vec3 area{0, 0, 0}; // outward: the mesh is counter-clockwise seen from outside
  for (std::size_t k = 0; k < v.size(); ++k)
    area += cross(mesh.position(v[k]) - p, mesh.position(v[(k + 1) % v.size()]) - p);
  const Vec3 n = normalized(area);
  const double cos45 = std::sqrt(0.5);
  for (int a = 0; a < 3; ++a) {
    if (p[a] - box.min[a] <= distance && -n[a] >= cos45)
      return true;
    if (box.max[a] - p[a] <= distance && n[a] >= cos45)
      return true;
  }
  return false;
}

/** Connected regions (faces sharing edges) of the faces where member(f): per face slot the region's
  * index (kInvalidIndex outside), and the regions' sizes. */
template <class Member>
std::vector<std::size_t>
faceRegions(const SimplexMesh& mesh, const Member& member, std::vector<std::uint32_t>& region)
{
  region.assign(mesh.faceCapacity(), kInvalidIndex);
  std::vector<std::size_t> sizes;
  std::vector<FaceId> stack;
  for (FaceId f : mesh.faces()) {
    if (!member(f) || region[f.idx()] != kInvalidIndex)
      continue;
    const std::uint32_t id = static_cast<std::uint32_t>(sizes.size());
    sizes.push_back(0);
    region[f.idx()] = id;
    stack.assign(1, f);
    while (!stack.empty()) {
      const FaceId g = stack.back();
      stack.pop_back();
      ++sizes[id];
      for (DartId d : mesh.faceDarts(g)) {
        const FaceId h = mesh.faceOf(mesh.twin(d));
        if (member(h) && region[h.idx()] == kInvalidIndex) {
          region[h.idx()] = id;
          stack.push_back(h);
        }
      }
    }
  }
  return sizes;
}

} // namespace

std::vector<std::uint8_t>
facesAcrossImageCuts(const SimplexMesh& mesh, const VolumeImage& image, double iso, Polarity polarity,
                     const SurfaceDistanceMap& surface, double distance, std::size_t min_region)
{
  if (image.empty())
    throw InvalidInputError("faces across image cuts: the volume image is empty");
  if (!std::isfinite(iso))
    throw InvalidInputError("faces across image cuts: the iso-value is not finite");
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw InvalidInputError("faces across image cuts: distance = " + std::to_string(distance) +
                            ", expected a finite value >= 0");
  const Bounds box = image.bounds();
  std::vector<std::uint8_t> flags(mesh.faceCapacity(), 0);
  for (FaceId f : mesh.faces()) {
    if (mesh.isBoundary(f))
      continue;
    const Vec3 p = facePoint(mesh, f);
    const double value = image.sample(p);
    if (!(polarity == Polarity::DarkerInside ? value <= iso : value >= iso))
      continue;
    Vec3 q;
    flags[f.idx()] = facesOutOfTheBox(mesh, f, p, box, distance) || (surface.nearest(p, q) && norm(q - p) > distance);
  }
  std::vector<std::uint32_t> region;
  const std::vector<std::size_t> sizes =
    faceRegions(mesh, [&](FaceId f) { return mesh.isAlive(f) && flags[f.idx()] != 0; }, region);
  for (FaceId f : mesh.faces())
    if (flags[f.idx()] && sizes[region[f.idx()]] < min_region)
      flags[f.idx()] = 0;
  return flags;
}

std::size_t
omitFragments(const SimplexMesh& mesh, std::vector<std::uint8_t>& omitted, double min_fraction)
{
  if (omitted.size() != mesh.faceCapacity())
    throw InvalidInputError("omit fragments: " + std::to_string(omitted.size()) + " flags for " +
                            std::to_string(mesh.faceCapacity()) + " face slots");
  if (!(min_fraction >= 0.0 && min_fraction <= 1.0))
    throw InvalidInputError("omit fragments: min fraction = " + std::to_string(min_fraction) + ", expected [0, 1]");
  const auto kept = [&](FaceId f) { return mesh.isAlive(f) && !mesh.isBoundary(f) && omitted[f.idx()] == 0; };
  std::vector<std::uint32_t> piece;
  const std::vector<std::size_t> sizes = faceRegions(mesh, kept, piece);
  std::size_t total = 0;
  for (std::size_t n : sizes)
    total += n;
  std::size_t flagged = 0;
  for (FaceId f : mesh.faces())
    if (piece[f.idx()] != kInvalidIndex &&
        static_cast<double>(sizes[piece[f.idx()]]) < min_fraction * static_cast<double>(total)) {
      omitted[f.idx()] = 1;
      ++flagged;
    }
  return flagged;
}

} // namespace pcl_simplex
