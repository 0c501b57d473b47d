#include <pcl_simplex/eval/self_intersection.h>
#include <pcl_simplex/intersection_finder.h>

namespace pcl_simplex {

namespace {

class BvhIntersectionFinder : public IntersectionFinder
{
public:
  explicit BvhIntersectionFinder(int threads) : threads_(threads) {}

  std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh) const override
  {
    eval::Mesh m;
    m.points.reserve(mesh.points.size());
    for (const Vec3& p : mesh.points)
      m.points.push_back({p.x, p.y, p.z});
    m.triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
      m.triangles.push_back({t[0], t[1], t[2]});
    eval::SelfIntersections s = eval::countSelfIntersections(m, 1e-9, threads_, 0);
    s.involved.resize(mesh.triangles.size(), 0);
    return std::move(s.involved);
  }

private:
  int threads_;
};

} // namespace

std::unique_ptr<IntersectionFinder>
makeIntersectionFinder(int threads)
{
  return std::make_unique<BvhIntersectionFinder>(threads);
}

} // namespace pcl_simplex
