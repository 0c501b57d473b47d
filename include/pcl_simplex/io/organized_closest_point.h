/**
 * \file organized_closest_point.h
 * \brief Closest data point on organized range data by projection onto the image (PCL-free).
 *
 * Delingette (1994) notes that for structured range data the closest data point "can be computed
 * in O(1) by projecting the normal line on the image". The classes here do that for two
 * sensor models:
 *  - CylindricalGridClosestPoint: a Cyberware-style cylindrical scan (row = height along the
 *    axis, column = angle around it), e.g. an echo file (echoCylindricalProjection());
 *  - PinholeGridClosestPoint: a pinhole range camera (Kinect/OpenNI or stereo frame), the
 *    intrinsics given or fitted by least squares on the organized cloud (fitPinholeIntrinsics()).
 *
 * **Algorithm.** A query is projected onto the grid (cell (r0, c0), clamped to the grid when the
 * projection falls outside it). The cells of a rectangular window centred there are scanned in
 * rings, the window growing one row pair or one column pair at a time. Every sample of a row
 * (column) lies, up to a deviation measured when the object is built, on a known surface: a
 * plane of constant height (a half-plane of constant angle) for the cylinder, a plane through
 * the camera centre for the pinhole. The distance from the query to the nearest surface of the
 * rows (columns) not yet scanned is therefore a lower bound LB on the distance to any sample
 * outside the window; LB is also raised to the distance from the query to the bounding range
 * of all samples (height/radius range, or bounding box). For the k nearest samples (the fit's
 * target averages k of them), the search stops
 *  - *exactly* when k samples are held and the k-th is not farther than LB (they are the true k
 *    nearest), or when LB > max_distance (no other sample lies within max_distance);
 *  - *approximately* when the window reaches the cap (getMaxWindowRadius(), default 3, i.e. at
 *    most 7 x 7 = 49 cells) before either happens. The window grows along the axis whose bound
 *    is the smaller one, so its extent follows max_distance / (local cell size) per axis.
 *
 * **What "O(1)" means here.** The work per query is one projection plus at most
 * (2R + 1)^2 cell visits, R = getMaxWindowRadius(), whatever the number of points: it does not
 * grow with the grid size (a kd-tree query is O(log n) with a larger constant and, in PCL's
 * KdTreeFLANN, an OpenMP region per call). It is *not* O(1) in max_distance: a large
 * max_distance relative to the cell size needs more rings to prove optimality, and the cap cuts
 * that off.
 *
 * **When it can differ from a kd-tree (approximate answers).** Only when the cap is reached
 * before the bound closes, i.e. when the nearest sample is more than about R cells away from the
 * query's projection, or none lies within R cells:
 *  - queries far from the surface (relative to the cell size) with a large max_distance, e.g. the
 *    initial sphere of the reconstruction with D = 0.5 x diagonal: the best sample of the window
 *    (or none) is returned instead of the true nearest;
 *  - queries projecting onto voids (holes, background, unscanned longitudes) whose nearest
 *    sample is farther than R cells in the image;
 *  - self-occluded or grazing regions and depth discontinuities: two points close in 3-D can be
 *    far apart in the image (the far side of a jump edge, a surface seen edge-on, a concavity of
 *    the cylinder that several angles see), so the true nearest sample lies outside the window;
 *  - queries on or very near the cylinder axis (the angle is undefined, the column bound is 0)
 *    or behind the pinhole camera.
 * search() tells exact from approximate answers; setFallback() delegates approximate ones to
 * another query (e.g. the kd-tree), which makes closest() exact for every query at the cost of
 * the fallback for those queries only.
 *
 * Distances are computed in double precision on the stored samples; ties are resolved like
 * BruteForceClosestPoint only up to the order of the visit (an equally distant sample may be
 * returned). All query methods are const, use no mutable state and are safe to call from
 * several threads; the setters are not (configure the object before sharing it).
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/types.h>
#include <pcl_simplex/io/cyberware_echo.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace io {

/** \brief An organized grid of 3-D points, row-major; a non-finite point (NaN) is a void. */
struct OrganizedGrid
{
  int rows = 0;             ///< image height
  int cols = 0;             ///< image width
  std::vector<Vec3> points; ///< points[row * cols + col]

  /** \brief Point at (row, col); no bounds check. */
  const Vec3&
  at(int row, int col) const
  {
    return points[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
                  static_cast<std::size_t>(col)];
  }
  /** \brief True unless the point is a void (any coordinate non-finite). */
  static bool
  isValid(const Vec3& p)
  {
    return isFinite(p);
  }
};

/** \brief The echo samples as a grid (double precision, voids = NaN), same layout as
 * echoToPointCloud(). Build from the pcl::PointCloud instead (organizedGridFromCloud()) when the
 * answers must be bit-identical to a search over that (float) cloud. */
OrganizedGrid
echoToGrid(const EchoRangeImage& image);

/** \brief Outcome of OrganizedGridClosestPoint::search(). */
enum class OrganizedSearchStatus
{
  EXACT_FOUND,      ///< the returned sample is the nearest one (within max_distance)
  EXACT_NONE,       ///< proven: no sample within max_distance
  APPROXIMATE_FOUND,///< window cap reached: best sample of the window, maybe not the nearest
  APPROXIMATE_NONE  ///< window cap reached with no sample within max_distance in the window
};

/** \brief Status and cost of one organized search. */
struct OrganizedSearchResult
{
  OrganizedSearchStatus status = OrganizedSearchStatus::EXACT_NONE;
  int cells = 0; ///< grid cells visited

  /** \brief A sample was returned. */
  bool
  found() const
  {
    return status == OrganizedSearchStatus::EXACT_FOUND ||
           status == OrganizedSearchStatus::APPROXIMATE_FOUND;
  }
  /** \brief The answer is proven equal to a brute-force search. */
  bool
  exact() const
  {
    return status == OrganizedSearchStatus::EXACT_FOUND ||
           status == OrganizedSearchStatus::EXACT_NONE;
  }
};

/** \brief Largest accepted window radius ((2 * 16 + 1)^2 = 1089 cells). */
constexpr int ORGANIZED_MAX_WINDOW_RADIUS_LIMIT = 16;
/** \brief Default window radius: at most 7 x 7 cells per query. */
constexpr int ORGANIZED_DEFAULT_WINDOW_RADIUS = 3;
/** \brief Largest k of nearest() (the fit's target averages at most 64 points). */
constexpr std::size_t ORGANIZED_MAX_NEIGHBORS = 64;

/** \brief Common part of the organized queries: grid, window cap, optional fallback. */
class OrganizedGridClosestPoint : public ClosestPointQuery
{
public:
  ~OrganizedGridClosestPoint() override = default;

  /** \brief Closest sample within max_distance: nearest() with k = 1. */
  bool
  closest(const Vec3& query, double max_distance, Vec3& point) const override;

  /** \brief The k nearest samples within max_distance, nearest first: searchNearest(); if its
   * answer is approximate and a fallback is set, the fallback's answer. Never returns a void or a
   * sample farther than max_distance. k <= ORGANIZED_MAX_NEIGHBORS. */
  std::size_t
  nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const override;

  /** \brief ORGANIZED_MAX_NEIGHBORS, or less if the fallback supports less. */
  std::size_t
  maxNeighbors() const override;

  /** \brief Number of valid (non-void) samples. */
  std::size_t
  size() const override
  {
    return valid_count_;
  }

  /** \brief The windowed search alone (no fallback), with its status, for the k nearest samples:
   * EXACT_FOUND when they are proven to be the k nearest within max_distance (or all of those, if
   * fewer), the window's best otherwise.
   * \param[in] query the query position (a non-finite query gives EXACT_NONE)
   * \param[in] k 1 to ORGANIZED_MAX_NEIGHBORS
   * \param[in] max_distance search radius (not > 0 gives EXACT_NONE)
   * \param[out] points room for k samples, nearest first \param[out] count how many were found */
  virtual OrganizedSearchResult
  searchNearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points, std::size_t& count) const = 0;

  /** \brief searchNearest() with k = 1.
   * \param[out] point the sample found, when status is *_FOUND */
  OrganizedSearchResult
  search(const Vec3& query, double max_distance, Vec3& point) const;

  /** \brief Window cap: at most (2 radius + 1)^2 cells per query.
   * \throw InvalidInputError unless 0 <= radius <= ORGANIZED_MAX_WINDOW_RADIUS_LIMIT */
  void
  setMaxWindowRadius(int radius);
  /** \brief Current window cap (default ORGANIZED_DEFAULT_WINDOW_RADIUS). */
  int
  getMaxWindowRadius() const
  {
    return max_radius_;
  }

  /** \brief Query used by closest() when search() is approximate (nullptr: none, the window's
   * best answer is returned). It must index the same samples and be thread-safe. */
  void
  setFallback(std::shared_ptr<const ClosestPointQuery> fallback)
  {
    fallback_ = std::move(fallback);
  }
  /** \brief The fallback query, or nullptr. */
  const std::shared_ptr<const ClosestPointQuery>&
  getFallback() const
  {
    return fallback_;
  }

  /** \brief The grid the queries run on. */
  const OrganizedGrid&
  grid() const
  {
    return grid_;
  }

  /** \brief The valid samples in row-major order (the order of the finite points of the cloud,
   * i.e. the `points` argument reconstructSurface() expects with this query). */
  std::vector<Vec3>
  validPoints() const;

protected:
  /** \brief Takes the grid. \throw InvalidInputError for bad dimensions or no valid sample. */
  explicit OrganizedGridClosestPoint(OrganizedGrid grid, const char* class_name);

  OrganizedGrid grid_;
  std::size_t valid_count_ = 0;
  int max_radius_ = ORGANIZED_DEFAULT_WINDOW_RADIUS;
  std::shared_ptr<const ClosestPointQuery> fallback_;
};

/** \brief Cylindrical projection of a grid.
 *
 * A point p has height h = (p - origin) . axis, angle theta = atan2((p - origin) . quarter,
 * (p - origin) . zero) and radius rho (distance to the axis). Row r holds height
 * height0 + r * height_step, column c angle theta0 + c * theta_step. */
struct CylindricalProjection
{
  Vec3 origin{0.0, 0.0, 0.0};             ///< a point on the axis (height 0)
  Vec3 axis{0.0, 1.0, 0.0};               ///< unit axis direction (height grows along it)
  Vec3 zero_direction{0.0, 0.0, -1.0};    ///< unit, orthogonal to axis: theta = 0
  Vec3 quarter_direction{1.0, 0.0, 0.0};  ///< unit, orthogonal to both: theta = pi / 2
  double theta0 = 0.0;                    ///< angle of column 0 (rad)
  double theta_step = 0.0;                ///< angle between columns (rad, != 0, sign = direction)
  double height0 = 0.0;                   ///< height of row 0
  double height_step = 0.0;               ///< height between rows (!= 0)
  bool wrap = false;                      ///< columns close around the axis (cols |step| ~ 2 pi)
};

/** \brief The projection of a decoded cylindrical echo grid (as cyberware_echo.h computes the
 * coordinates): axis +y through the origin, theta = 0 towards -z, pi/2 towards +x,
 * theta0 = (first_lg - LGMIN) LGINCR 1e-6, height0 = (first_lt - LTMIN) LTINCR 1e-6 -
 * (NLT / 2) LTINCR 1e-6; wrap when the whole longitude range is kept and NLG LGINCR ~ 2 pi.
 * \throw InvalidInputError for SPACE=CARTESIAN (an orthographic grid, not handled here) */
CylindricalProjection
echoCylindricalProjection(const EchoRangeImage& image);

/** \brief O(1) closest sample on a cylindrical range grid (see the file comment). */
class CylindricalGridClosestPoint : public OrganizedGridClosestPoint
{
public:
  /** \brief Builds the query and measures how far the samples stray from their cells.
   * \param[in] grid the samples (voids = NaN)
   * \param[in] projection the cylindrical projection of the grid
   * \param[in] tolerance largest accepted deviation of a sample from its cell, in cells (0, 0.5]:
   *            height vs. its row; angle vs. its column (samples within 1e-9 of the extent of the
   *            data from the axis are exempt from the angle check)
   * \throw InvalidInputError for bad dimensions or projection, no valid sample, or a sample
   *        outside its cell by more than tolerance (the message names the cell and values) */
  CylindricalGridClosestPoint(OrganizedGrid grid,
                              const CylindricalProjection& projection,
                              double tolerance = 0.5);

  OrganizedSearchResult
  searchNearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points,
                std::size_t& count) const override;

  /** \brief The projection. */
  const CylindricalProjection&
  projection() const
  {
    return proj_;
  }
  /** \brief Largest distance of a sample from the height plane of its row. */
  double
  heightDeviation() const
  {
    return dev_height_;
  }
  /** \brief Largest distance of a sample from the angle half-plane of its column. */
  double
  angleDeviation() const
  {
    return dev_angle_;
  }

private:
  CylindricalProjection proj_;
  double dev_height_ = 0.0;
  double dev_angle_ = 0.0;
  double h_min_ = 0.0, h_max_ = 0.0;     // height range of the samples
  double rho_min_ = 0.0, rho_max_ = 0.0; // radius range of the samples
};

/** \brief Builds the cylindrical query of an echo image from its own (double) samples.
 * \throw InvalidInputError as echoCylindricalProjection() and the constructor */
std::unique_ptr<CylindricalGridClosestPoint>
makeEchoClosestPoint(const EchoRangeImage& image);

/** \brief Pinhole camera: u = fx x / z + cx (column), v = fy y / z + cy (row), in the frame of
 * the points (camera centre at the origin, looking along +z). */
struct PinholeIntrinsics
{
  double fx = 0.0; ///< pixels per unit of x / z (!= 0)
  double fy = 0.0; ///< pixels per unit of y / z (!= 0)
  double cx = 0.0; ///< column of the principal point
  double cy = 0.0; ///< row of the principal point
};

/** \brief Result of fitPinholeIntrinsics(). */
struct PinholeFit
{
  bool ok = false;             ///< a fit was computed (enough well-spread samples, all z > 0)
  std::string message;         ///< why not, when !ok
  PinholeIntrinsics intrinsics;
  std::size_t samples = 0;     ///< valid samples used
  double rms_u = 0.0;          ///< RMS column residual (pixels)
  double rms_v = 0.0;          ///< RMS row residual (pixels)
  double max_residual = 0.0;   ///< largest |residual| over u and v (pixels)
};

/** \brief Least squares fit of u = fx x/z + cx and v = fy y/z + cy over the valid samples
 * (two independent 2-parameter regressions), with the residuals in pixels.
 * Does not throw for data that does not fit (ok = false, message says why).
 * \throw InvalidInputError when rows * cols != points.size() */
PinholeFit
fitPinholeIntrinsics(const OrganizedGrid& grid);

/** \brief O(1) closest sample on a pinhole range image (see the file comment). */
class PinholeGridClosestPoint : public OrganizedGridClosestPoint
{
public:
  /** \brief Builds the query and measures the reprojection deviation of the samples.
   * \param[in] grid the samples (voids = NaN), in the camera frame
   * \param[in] intrinsics the camera
   * \param[in] tolerance largest accepted |u - col| and |v - row| of a sample, pixels (0, 0.5]
   * \throw InvalidInputError for bad dimensions or intrinsics, no valid sample, a sample with
   *        z <= 0, or a sample reprojecting farther than tolerance from its pixel */
  PinholeGridClosestPoint(OrganizedGrid grid, const PinholeIntrinsics& intrinsics,
                          double tolerance = 0.5);

  OrganizedSearchResult
  searchNearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points,
                std::size_t& count) const override;

  /** \brief The intrinsics. */
  const PinholeIntrinsics&
  intrinsics() const
  {
    return k_;
  }
  /** \brief Largest |u - col| of a sample (pixels). */
  double
  columnDeviation() const
  {
    return dev_u_;
  }
  /** \brief Largest |v - row| of a sample (pixels). */
  double
  rowDeviation() const
  {
    return dev_v_;
  }

private:
  PinholeIntrinsics k_;
  double dev_u_ = 0.0, dev_v_ = 0.0;
  Vec3 box_min_{0.0, 0.0, 0.0}, box_max_{0.0, 0.0, 0.0}; // bounding box of the samples
};

} // namespace io
} // namespace pcl_simplex
