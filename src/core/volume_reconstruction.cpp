#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/image_cut.h>
#include <pcl_simplex/core/iso_points.h>
#include <pcl_simplex/core/surface_distance_map.h>
#include <pcl_simplex/core/volume_reconstruction.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace pcl_simplex {

namespace {

/** Half the median gradient magnitude at the points: the edges of the surface, not the noise. */
double
defaultMinGradient(const VolumeImage& image, const std::vector<Vec3>& points)
{
  std::vector<double> g;
  g.reserve(points.size());
  for (const Vec3& p : points)
    g.push_back(norm(image.gradient(p)));
  auto mid = g.begin() + static_cast<std::ptrdiff_t>(g.size() / 2);
  std::nth_element(g.begin(), mid, g.end());
  return 0.5 * *mid;
}

/** Open the faces across the image's cuts of the object, and the small pieces of membrane that the
  * openings would leave, as holes (end_contours.h); the counts go to result. */
void
openCuts(const VolumeImage& image, const VolumeFitParams& volume, const SurfaceDistanceMap& surface,
         VolumeReconstructionResult& result)
{
  ReconstructionResult& fit = result.fit;
  if (!(volume.open_cuts > 0.0))
    return;
  const Vec3& s = image.spacing();
  std::vector<std::uint8_t> flags = facesAcrossImageCuts(fit.mesh, image, volume.iso, volume.line.polarity, surface,
                                                         volume.open_cuts * std::max({s.x, s.y, s.z}));
  result.cut_faces = static_cast<std::size_t>(std::count(flags.begin(), flags.end(), std::uint8_t(1)));
  if (result.cut_faces == 0)
    return;
  if (volume.min_piece > 0.0)
    result.fragment_faces = omitFragments(fit.mesh, flags, volume.min_piece);
  const ZoneOpening z = openZones(fit.mesh, flags);
  fit.end_contours += z.holes;
  fit.opened_faces += z.faces_removed;
  fit.zones_kept_closed += z.kept_closed;
}

} // namespace

void
VolumeFitParams::validate() const
{
  if (!std::isfinite(iso))
    throw InvalidInputError("iso = " + std::to_string(iso) + ", expected a finite value");
  if (!(std::isfinite(min_gradient) && min_gradient >= 0.0))
    throw InvalidInputError("min gradient = " + std::to_string(min_gradient) + ", expected a finite value >= 0");
  if (point_stride < 1)
    throw InvalidInputError("point stride = 0, expected >= 1");
  detail::requireInRange(open_cuts, 0.0, 100.0, false, "open cuts");
  detail::requireInRange(min_piece, 0.0, 1.0, false, "min piece");
  line.validate();
}

ReconstructionParams
volumeReconstructionDefaults()
{
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere; // the paper's Figure 5: a sphere around the data
  p.dynamics.constraint = ShapeConstraint::NormalContinuity;
  p.dynamics.data_attraction = 0.0;
  p.data.neighbors = 1;
  p.refinement.noise_stop = 0.0;
  return p;
}

VolumeReconstructionResult
reconstructFromVolume(const VolumeImage& image, const VolumeFitParams& volume, const ReconstructionParams& params,
                      const ReconstructionInputs& inputs)
{
  volume.validate();
  params.validate();
  if (image.empty())
    throw InvalidInputError("the volume image is empty");
  if (inputs.query != nullptr || inputs.normal_line != nullptr)
    throw InvalidInputError("reconstructFromVolume: the image provides the queries, leave query and normal_line unset");
  VolumeReconstructionResult result;
  const std::vector<Vec3> all = isoSurfacePoints(image, volume.iso, 1, params.threads);
  result.iso_points = all.size();
  if (all.size() < 4) {
    const auto [lo, hi] = std::minmax_element(image.values().begin(), image.values().end());
    throw InvalidInputError("the iso-value " + std::to_string(volume.iso) + " crosses " + std::to_string(all.size()) +
                            " voxel edges, at least 4 are needed (image values " + std::to_string(*lo) + " to " +
                            std::to_string(*hi) + ")");
  }
  std::vector<Vec3> points;
  points.reserve(all.size() / volume.point_stride + 1);
  for (std::size_t i = 0; i < all.size(); i += volume.point_stride)
    points.push_back(all[i]);
  result.points = points.size();

  const SurfaceDistanceMap near(image, all, params.threads);
  std::unique_ptr<NormalLineQuery> query;
  if (volume.mode == ImageForceMode::Iso)
    query = std::make_unique<IsoCrossingQuery>(image, volume.iso, volume.line, &near);
  else {
    result.min_gradient = volume.min_gradient > 0.0 ? volume.min_gradient : defaultMinGradient(image, all);
    query = std::make_unique<GradientEdgeQuery>(image, result.min_gradient, volume.line, params.threads, &near,
                                                volume.iso);
  }
  ReconstructionInputs in = inputs;
  in.normal_line = query.get();
  result.fit = reconstructSurface(points, params, in);
  if (!result.fit.cancelled)
    openCuts(image, volume, near, result);
  return result;
}

} // namespace pcl_simplex
