/**
 * \file volume_reconstruction.h
 * \brief The fit of a simplex mesh to an iso-surface or the edges of a volume image (the paper's CT
 *  skull, Delingette 1994 §5, Figure 5), on the schedule of reconstructSurface().
 *
 * reconstructFromVolume() samples the iso-surface at the voxel-edge crossings (iso_points.h); they
 * are the fit's points (bounds, point spacing, vertex budget, data-to-mesh pull, opening where no
 * point is near), while the external force searches the image along every vertex's normal
 * (image_force.h): the nearest iso crossing, or the nearest maximum of the gradient magnitude,
 * bounded by the distance to the nearest iso point (surface_distance_map.h), which is the target
 * where the line finds nothing. Stages, adaptation, refinement and clean-up are those of
 * reconstructSurface(); afterwards the faces spanning a cut of the object by the image border are
 * left out (image_cut.h).
 */
#pragma once

#include <pcl_simplex/core/image_force.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/volume_image.h>

#include <cstddef>

namespace pcl_simplex {

/** \brief What the image force looks for along the normals. */
enum class ImageForceMode
{
  Iso, ///< the nearest crossing of the iso-value
  Edge ///< the nearest local maximum of the gradient magnitude
};

/** \brief The surface to fit in a volume image, and how the image is searched. */
struct VolumeFitParams
{
  /** \brief Iso-value of the surface: its voxel-edge crossings are the fit's points (both modes)
    *  and, in Iso mode, the force's target. */
  double iso = 0.0;
  ImageForceMode mode = ImageForceMode::Iso;
  /** \brief Edge mode: smallest gradient magnitude of an edge (image value per world unit), >= 0;
    *  0 = half the median gradient magnitude at the iso-surface points. */
  double min_gradient = 0.0;
  /** \brief The march along the normals (its polarity says on which side of iso the object is). */
  LineSearchParams line;
  /** \brief Keep every point_stride-th iso-surface point for the fit, >= 1. */
  std::size_t point_stride = 1;
  /** \brief Leave out the faces spanning a cut of the object by the image border (image_cut.h), with
    *  this distance in voxels of the largest spacing, [0, 100]; 0 = keep them. */
  double open_cuts = 1.5;
  /** \brief When faces are left out, connected pieces of the rest with fewer than this fraction of its
    *  faces are left out too (fragments between openings), [0, 1]; 0 = keep them. */
  double min_piece = 0.05;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Result of reconstructFromVolume(). */
struct VolumeReconstructionResult
{
  ReconstructionResult fit;   ///< the mesh and the fit's report (its holes include the image cuts')
  std::size_t iso_points = 0; ///< voxel-edge crossings of the iso-value
  std::size_t points = 0;     ///< those given to the fit (after point_stride)
  std::size_t cut_faces = 0;  ///< faces left out across a cut of the object by the image border
  std::size_t fragment_faces = 0; ///< faces of the small pieces left out (VolumeFitParams::min_piece)
  double min_gradient = 0.0;  ///< Edge mode: the threshold used (world units)
};

/** \brief The defaults of ReconstructionParams with what suits an iso-surface: normal continuity
  *  (the mean-curvature constraint of the internal force sends folded vertices of the CT skull
  *  hundreds of millimetres away), no data-to-mesh pull (the iso points of inner surfaces would
  *  pull the outer model in), the nearest point as the refinement's target and refinement to the
  *  budget (no scanner noise: the iso points' scatter about a quadric is the voxels' staircase). */
ReconstructionParams volumeReconstructionDefaults();

/** \brief Fit a simplex mesh to the surface of a volume image.
  * \param[in] image the volume (must outlive the call only)
  * \param[in] volume iso-value, force mode, line search and opening at the image's cuts
  * \param[in] params the schedule, as for reconstructSurface() (see volumeReconstructionDefaults())
  * \param[in] inputs initial mesh, progress callback, crossing-triangle search; query and normal_line
  *            must be unset (the image provides them)
  * \throw InvalidInputError for bad parameters or fewer than 4 iso-surface points (the message gives
  *        the image's value range); NumericalError if the solver breaks down */
VolumeReconstructionResult reconstructFromVolume(const VolumeImage& image, const VolumeFitParams& volume,
                                                 const ReconstructionParams& params,
                                                 const ReconstructionInputs& inputs = {});

} // namespace pcl_simplex
