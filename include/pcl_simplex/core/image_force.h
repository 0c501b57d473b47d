/**
 * \file image_force.h
 * \brief The external force of volume images: targets searched along each vertex's normal line
 *  (Delingette 1994, §3.3: "for volumetric images, [the closest point] is computed in O(1) by
 *  projecting the normal line on the image").
 *
 * Both queries march along the line P + t n from t = 0 outward on both sides at once, in steps of a
 * fraction of a voxel, on the trilinear interpolant of the image, and return the crossing nearest to
 * P (smallest |t| <= D), refined by bisection:
 *  - IsoCrossingQuery: where the image crosses an iso-value;
 *  - GradientEdgeQuery: where the gradient magnitude |grad I| has a local maximum along the line
 *    (the zero of the derivative of log |grad I| along the line, from + to -) of at least a threshold.
 * Crossings can be restricted to one polarity (LineSearchParams::polarity): where the image falls
 * along the outward normal (the object is brighter, the default) or rises. The line does not see
 * through a surface: in each direction only the first crossing counts (the first strong edge), and
 * one of the other polarity ends the search that way. From outside, a vertex is drawn to the
 * object's outer surface; from inside, back out; through a cut of the object by the image border
 * (the line enters the box inside the object), to nothing.
 * Given a SurfaceDistanceMap of the surface's points, the search is bounded by the distance to the
 * nearest surface point (LineSearchParams::near_ratio), and that point is the target where the line
 * finds nothing, from outside the object: the normal-line crossing near the surface, where it is
 * accurate, and the closest point farther away, where a normal line through an opening or along a
 * fold meets a far wall (the approach from an enclosing sphere and membranes across openings then
 * behave as with points).
 * The number of steps is bounded (LineSearchParams::max_steps on each side; for a larger D the steps
 * grow), so a query costs O(1) whatever the image size. Only the part of the line inside the box of
 * the voxel centres is searched: there is no data outside. Positions and distances are in world
 * units (the image's spacing and origin). The queries are const and thread-safe; the image must
 * outlive them.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/surface_distance_map.h>
#include <pcl_simplex/core/volume_image.h>

#include <limits>
#include <vector>

namespace pcl_simplex {

/** \brief Which crossings are targets, by the direction the image changes in along the outward
  *  normal (the simplex mesh's normals point outward). */
enum class Polarity
{
  Any,            ///< every crossing
  BrighterInside, ///< the object is above the iso-value (CT bone and skin): the image falls outward
  DarkerInside    ///< the object is below the iso-value (air cavities, a distance field): it rises outward
};

/** \brief How a normal line is searched. */
struct LineSearchParams
{
  /** \brief March step as a fraction of the smallest voxel spacing, (0, 1]. Two crossings closer
    *  than a step (a structure thinner than it) can be missed. */
  double step = 0.25;
  /** \brief Most steps on each side of the vertex, [4, 100000]: when D exceeds step x max_steps the
    *  step grows to D / max_steps (the long-range approach needs no sub-voxel march). */
  int max_steps = 256;
  /** \brief Bisection of a bracketed crossing down to this fraction of the smallest spacing, (0, 0.5]. */
  double tolerance = 1e-3;
  /** \brief The polarity of the targets: a first crossing of the other one ends the search in its
    *  direction (see the file documentation). */
  Polarity polarity = Polarity::BrighterInside;
  /** \brief With a SurfaceDistanceMap, a crossing along the normal is a target only within
    *  near_ratio x the distance d to the nearest surface point + near_slack voxels, >= 1; beyond
    *  (a normal through an opening of the surface, or tilted by a fold, meets a far wall) the
    *  nearest surface point is the target instead. */
  double near_ratio = 1.5;
  /** \brief ... in voxels of the largest spacing, [0, 100] (covers the map's sub-voxel error). */
  double near_slack = 1.0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief What both image forces share: the bounded search along the normal, the nearest surface
  *  point of the map where it finds nothing, the batch over the vertices. */
class NormalLineSearch : public NormalLineQuery
{
public:
  /** \brief The target nearest to position on position + t normal, |t| <= max_distance (see the
    *  file documentation for the map). \return false when there is none (or position / normal is
    *  not finite, or normal is zero) */
  bool target(const Vec3& position, const Vec3& normal, double max_distance, Vec3& target) const;
  /** \brief target() for n vertices, in an OpenMP loop of `threads` threads (0 = OpenMP's default). */
  void targetsAlongNormals(const Vec3* positions, const Vec3* normals, std::size_t n, double max_distance,
                           Vec3* targets, std::uint8_t* found, int threads = 0) const override;

protected:
  /** \param[in] object_iso the iso-value that bounds the object, or NaN: with a map and a polarity,
    *  a position inside the image on the object's side of it gets no nearest surface point (inside
    *  tissue, the nearest iso point is an inner surface, and through a cut of the object by the image
    *  border it would pull the model into the object)
    * \throw InvalidInputError naming `what` for an empty image or bad line parameters */
  NormalLineSearch(const VolumeImage& image, const LineSearchParams& line, const SurfaceDistanceMap* near,
                   double object_iso, const char* what);
  /** \brief The crossing nearest to position on the line within |t| <= range. */
  virtual bool alongLine(const Vec3& position, const Vec3& normal, double range, Vec3& target) const = 0;
  const VolumeImage& image_;
  LineSearchParams line_;
  const SurfaceDistanceMap* near_;
  double object_iso_;
};

/** \brief Targets at the nearest crossing of an iso-value along the normal line. */
class IsoCrossingQuery : public NormalLineSearch
{
public:
  /** \param[in] near optional map of the surface's points (see the file documentation); not owned
    * \throw InvalidInputError for an empty image, a non-finite iso-value or bad line parameters */
  IsoCrossingQuery(const VolumeImage& image, double iso, const LineSearchParams& line = {},
                   const SurfaceDistanceMap* near = nullptr);
  double iso() const { return iso_; }

private:
  bool alongLine(const Vec3& position, const Vec3& normal, double range, Vec3& target) const override;
  double iso_;
};

/** \brief Targets at the nearest local maximum of the gradient magnitude along the normal line. */
class GradientEdgeQuery : public NormalLineSearch
{
public:
  /** \brief Computes |grad I| and its logarithm at every voxel (two floats per voxel, `threads` OpenMP threads).
    * \param[in] min_gradient smallest accepted |grad I| at the maximum (image value per world unit), >= 0
    * \param[in] near optional map of the surface's points (see the file documentation); not owned
    * \param[in] object_iso with near: the iso-value bounding the object (see NormalLineSearch), or NaN
    * \throw InvalidInputError for an empty image, a bad threshold or bad line parameters */
  GradientEdgeQuery(const VolumeImage& image, double min_gradient, const LineSearchParams& line = {},
                    int threads = 0, const SurfaceDistanceMap* near = nullptr,
                    double object_iso = std::numeric_limits<double>::quiet_NaN());
  /** \brief |grad I| (trilinear between the voxels) at a world position. */
  double gradientMagnitude(const Vec3& world) const;
  double minGradient() const { return min_gradient_; }

private:
  bool alongLine(const Vec3& position, const Vec3& normal, double range, Vec3& target) const override;
  double min_gradient_;
  std::vector<float> magnitude_;     ///< |grad I| per voxel
  std::vector<float> log_magnitude_; ///< log(|grad I| + 1e-6 max |grad I|): the maxima's signal
};

} // namespace pcl_simplex
