#include <pcl_simplex/core/bvh.h>
#include <pcl_simplex/core/point_triangle.h>

#include <algorithm>
#include <array>
#include <numeric>

namespace pcl_simplex {

namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr int kMaxDepth = 60; // deeper subtrees become (large) leaves; keeps the query stack bounded
constexpr int kBins = 16;
constexpr int kStackSize = 2 * kMaxDepth + 8;

struct Box
{
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};

  void
  grow(const double* l, const double* h)
  {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], l[k]);
      hi[k] = std::max(hi[k], h[k]);
    }
  }

  void
  grow(const double* p)
  {
    grow(p, p);
  }

  void
  grow(const Vec3& p)
  {
    const double q[3] = {p.x, p.y, p.z};
    grow(q, q);
  }

  double
  halfArea() const
  {
    if (lo[0] > hi[0])
      return 0.0;
    const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    return dx * dy + dy * dz + dz * dx;
  }
};

struct BuildData
{
  std::vector<Box> boxes;
  std::vector<std::array<double, 3>> centroids;
};

inline double
squaredDistanceToBox(const Vec3& p, const double* lo, const double* hi)
{
  const double q[3] = {p.x, p.y, p.z};
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double below = lo[k] - q[k];
    const double above = q[k] - hi[k];
    const double d = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
    d2 += d * d;
  }
  return d2;
}

inline double
squaredDistanceToSlot(const Vec3& p, const double* c)
{
  const Vec3 a{c[0], c[1], c[2]};
  const Vec3 b{c[3], c[4], c[5]};
  const Vec3 cc{c[6], c[7], c[8]};
  return squaredDistancePointTriangle(p, a, b, cc);
}

} // namespace

void
TriangleBvh::build(const TriangleMesh& mesh)
{
  std::vector<std::uint32_t> ids(mesh.triangles.size());
  std::iota(ids.begin(), ids.end(), 0u);
  buildNodes(mesh, std::move(ids));
}

void
TriangleBvh::build(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangle_ids)
{
  buildNodes(mesh, triangle_ids);
}

void
TriangleBvh::buildNodes(const TriangleMesh& mesh, std::vector<std::uint32_t> ids)
{
  nodes_.clear();
  corners_.clear();
  ids_.clear();
  slot_of_.assign(mesh.triangles.size(), ClosestPointResult::kNoTriangle);
  const std::size_t n = ids.size();
  if (n == 0)
    return;

  BuildData data;
  data.boxes.resize(n);
  data.centroids.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[ids[i]];
    Box& box = data.boxes[i];
    for (int k = 0; k < 3; ++k)
      box.grow(mesh.points[t[k]]);
    for (int k = 0; k < 3; ++k)
      data.centroids[i][k] = 0.5 * (box.lo[k] + box.hi[k]);
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);

  struct Task
  {
    std::uint32_t node;
    std::uint32_t begin, end;
    int depth;
  };
  nodes_.reserve(2 * n / kLeafSize + 2);
  nodes_.push_back(Node{});
  std::vector<Task> tasks{{0u, 0u, static_cast<std::uint32_t>(n), 1}};
  std::vector<std::uint32_t> bin_of(n);

  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    Box bounds, centroid_bounds;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      bounds.grow(data.boxes[order[i]].lo, data.boxes[order[i]].hi);
      centroid_bounds.grow(data.centroids[order[i]].data());
    }
    Node& node = nodes_[task.node];
    std::copy(bounds.lo, bounds.lo + 3, node.lo);
    std::copy(bounds.hi, bounds.hi + 3, node.hi);
    const std::uint32_t count = task.end - task.begin;
    auto make_leaf = [&]() {
      Node& leaf = nodes_[task.node];
      leaf.first = task.begin;
      leaf.count = count;
    };
    if (count <= kLeafSize || task.depth >= kMaxDepth) {
      make_leaf();
      continue;
    }

    // Binned SAH along the longest axis of the centroids' box (binning all three axes costs three
    // times the build for trees that are barely better on surface meshes).
    int best_axis = -1;
    int best_split = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (centroid_bounds.hi[k] - centroid_bounds.lo[k] > centroid_bounds.hi[axis] - centroid_bounds.lo[axis])
        axis = k;
    if (const double extent = centroid_bounds.hi[axis] - centroid_bounds.lo[axis]; extent > 0.0) {
      const double inv = kBins / extent;
      Box bin_box[kBins];
      std::uint32_t bin_count[kBins] = {};
      for (std::uint32_t i = task.begin; i < task.end; ++i) {
        const std::uint32_t item = order[i];
        int b = static_cast<int>((data.centroids[item][axis] - centroid_bounds.lo[axis]) * inv);
        b = std::min(std::max(b, 0), kBins - 1);
        ++bin_count[b];
        bin_box[b].grow(data.boxes[item].lo, data.boxes[item].hi);
      }
      double right_area[kBins];
      std::uint32_t right_count[kBins];
      Box acc;
      std::uint32_t acc_count = 0;
      for (int b = kBins - 1; b > 0; --b) {
        acc.grow(bin_box[b].lo, bin_box[b].hi);
        acc_count += bin_count[b];
        right_area[b] = acc.halfArea();
        right_count[b] = acc_count;
      }
      Box left;
      std::uint32_t left_count = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        left.grow(bin_box[b].lo, bin_box[b].hi);
        left_count += bin_count[b];
        if (left_count == 0 || right_count[b + 1] == 0)
          continue;
        const double cost = left.halfArea() * left_count + right_area[b + 1] * right_count[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_split = b;
        }
      }
    }
    if (best_axis < 0) {
      // All centroids coincide: nothing separates these triangles.
      make_leaf();
      continue;
    }

    std::uint32_t* first = order.data() + task.begin;
    std::uint32_t* last = order.data() + task.end;
    const double lo = centroid_bounds.lo[best_axis];
    const double inv = kBins / (centroid_bounds.hi[best_axis] - lo);
    std::uint32_t* middle = std::partition(first, last, [&](std::uint32_t item) {
      int b = static_cast<int>((data.centroids[item][best_axis] - lo) * inv);
      b = std::min(std::max(b, 0), kBins - 1);
      return b <= best_split;
    });
    if (middle == first || middle == last) {
      middle = first + count / 2;
      std::nth_element(first, middle, last, [&](std::uint32_t a, std::uint32_t b) {
        return data.centroids[a][best_axis] < data.centroids[b][best_axis];
      });
    }
    const std::uint32_t mid = static_cast<std::uint32_t>(middle - order.data());
    const std::uint32_t left_child = static_cast<std::uint32_t>(nodes_.size());
    nodes_[task.node].first = left_child;
    nodes_[task.node].count = 0;
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    tasks.push_back({left_child + 1, mid, task.end, task.depth + 1});
    tasks.push_back({left_child, task.begin, mid, task.depth + 1});
  }

  ids_.resize(n);
  corners_.resize(9 * n);
  for (std::size_t slot = 0; slot < n; ++slot) {
    const std::uint32_t id = ids[order[slot]];
    ids_[slot] = id;
    slot_of_[id] = static_cast<std::uint32_t>(slot);
    const auto& t = mesh.triangles[id];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        corners_[9 * slot + 3 * k + c] = mesh.points[t[k]][c];
  }
}

ClosestPointResult
TriangleBvh::closestPoint(const Vec3& p, double max_squared_distance, std::uint32_t hint) const
{
  ClosestPointResult result;
  if (nodes_.empty())
    return result;
  double best = max_squared_distance;
  std::uint32_t best_slot = ClosestPointResult::kNoTriangle;
  if (hint < slot_of_.size() && slot_of_[hint] != ClosestPointResult::kNoTriangle) {
    const std::uint32_t slot = slot_of_[hint];
    const double d2 = squaredDistanceToSlot(p, &corners_[9 * slot]);
    if (d2 < best) {
      best = d2;
      best_slot = slot;
    }
  }

  struct Entry
  {
    std::uint32_t node;
    double d2;
  };
  Entry stack[kStackSize];
  int top = 0;
  const Node* nodes = nodes_.data();
  const double* corners = corners_.data();
  double root_d2 = squaredDistanceToBox(p, nodes[0].lo, nodes[0].hi);
  if (root_d2 < best)
    stack[top++] = {0u, root_d2};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.d2 >= best)
      continue;
    std::uint32_t index = entry.node;
    for (;;) {
      const Node& node = nodes[index];
      if (node.count > 0) {
        for (std::uint32_t s = node.first; s < node.first + node.count; ++s) {
          if (s == best_slot)
            continue;
          const double d2 = squaredDistanceToSlot(p, corners + 9 * s);
          if (d2 < best) {
            best = d2;
            best_slot = s;
          }
        }
        break;
      }
      const std::uint32_t left = node.first;
      const std::uint32_t right = left + 1;
      const double dl = squaredDistanceToBox(p, nodes[left].lo, nodes[left].hi);
      const double dr = squaredDistanceToBox(p, nodes[right].lo, nodes[right].hi);
      const bool left_first = dl <= dr;
      const std::uint32_t near_node = left_first ? left : right;
      const std::uint32_t far_node = left_first ? right : left;
      const double near_d2 = left_first ? dl : dr;
      const double far_d2 = left_first ? dr : dl;
      if (near_d2 >= best)
        break;
      if (far_d2 < best)
        stack[top++] = {far_node, far_d2};
      index = near_node;
    }
  }
  if (best_slot == ClosestPointResult::kNoTriangle)
    return result;
  const double* c = corners + 9 * best_slot;
  result.point = closestPointOnTriangle(p, Vec3{c[0], c[1], c[2]}, Vec3{c[3], c[4], c[5]},
                                        Vec3{c[6], c[7], c[8]});
  result.squared_distance = best;
  result.triangle = ids_[best_slot];
  return result;
}

void
TriangleBvh::overlappingTriangles(const Vec3& box_lo, const Vec3& box_hi,
                                  std::vector<std::uint32_t>& out) const
{
  if (nodes_.empty())
    return;
  const double lo[3] = {box_lo.x, box_lo.y, box_lo.z};
  const double hi[3] = {box_hi.x, box_hi.y, box_hi.z};
  std::uint32_t stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.lo[0] > hi[0] || node.hi[0] < lo[0] || node.lo[1] > hi[1] || node.hi[1] < lo[1] ||
        node.lo[2] > hi[2] || node.hi[2] < lo[2])
      continue;
    if (node.count > 0) {
      for (std::uint32_t s = node.first; s < node.first + node.count; ++s) {
        const double* c = &corners_[9 * s];
        bool overlap = true;
        for (int k = 0; k < 3 && overlap; ++k) {
          const double tlo = std::min(c[k], std::min(c[3 + k], c[6 + k]));
          const double thi = std::max(c[k], std::max(c[3 + k], c[6 + k]));
          overlap = tlo <= hi[k] && thi >= lo[k];
        }
        if (overlap)
          out.push_back(ids_[s]);
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.first + 1;
  }
}

int
TriangleBvh::depth() const
{
  if (nodes_.empty())
    return 0;
  int max_depth = 0;
  std::vector<std::pair<std::uint32_t, int>> stack{{0u, 1}};
  while (!stack.empty()) {
    const auto [index, d] = stack.back();
    stack.pop_back();
    max_depth = std::max(max_depth, d);
    if (nodes_[index].count == 0) {
      stack.push_back({nodes_[index].first, d + 1});
      stack.push_back({nodes_[index].first + 1, d + 1});
    }
  }
  return max_depth;
}

} // namespace pcl_simplex
