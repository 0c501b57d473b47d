/**
 * \file envelope.h
 * \brief An initial mesh with the topology of the data: the envelope of the points.
 *
 * A sphere is genus 0: shrunk onto a shape with handles it spans each hole with a membrane that
 * touches no data. The envelope starts the fit from a closed surface that already has the data's
 * genus, the "shrink-wrapping" start of Kobbelt et al. (1999):
 *  1. the points are rasterised in a voxel grid (voxel h, from the resolution and the spacing);
 *  2. the shell of voxels whose centre lies within r voxels of a point is flood-filled from
 *     outside; r grows (0.75, 1, 1.5, 2, 3, 5, 8, ...) until the shell encloses an interior, which
 *     closes scan holes narrower than about 2 r voxels (a complete sample closes at r = 0.75 or 1:
 *     parts more than about 2.5 voxels apart stay apart);
 *  3. the filled solid (everything the flood fill did not reach) is eroded back by r - 1 voxels
 *     (a morphological closing; below r = 1 a dilation), and its surface is extracted by marching tetrahedra on the signed
 *     distance to the outside (a closed, consistently oriented 2-manifold by construction);
 *  4. components smaller than a fraction of the largest are dropped, the triangle mesh is taken to
 *     its dual simplex mesh and decimated by edge removals (removeEdge(), which keeps the topology)
 *     to the requested vertex count.
 * Handles narrower than about 2 voxels are closed, so the voxel must be a few times smaller than
 * the narrowest hole to keep: the default resolution resolves holes of 2 % of the diagonal.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief Parameters of buildEnvelope(). */
struct EnvelopeParams
{
  /** \brief Voxels along the bounding-box diagonal, 16 to 1024; the voxel is never smaller than
    *  1.5 point spacings (a finer grid would leave empty voxels between the samples). */
  int resolution = 100;
  /** \brief Largest closing radius, as a fraction of the diagonal, (0, 1]: scan holes wider than
    *  about twice this are not closed (the envelope then fails and the fit starts from a sphere). */
  double max_closing = 0.1;
  /** \brief The interior enclosed by the dilated shell must be at least this fraction of the
    *  filled solid, (0, 1): below it the flood fill leaked through a hole. */
  double min_interior = 0.1;
  /** \brief Components of the surface with fewer triangles than this fraction of the largest are
    *  dropped (isolated clusters of points), [0, 1]. */
  double min_component = 0.01;
  /** \brief Vertices of the decimated envelope, >= 20 (more are kept where a handle or a thin part
    *  cannot be coarsened further without changing the topology). */
  int vertices = 2000;
  /** \brief OpenMP threads, 0 = OpenMP's default. */
  int threads = 0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief What buildEnvelope() made. */
struct Envelope
{
  SimplexMesh mesh;           ///< the closed simplex mesh (empty when !ok)
  bool ok = false;            ///< an envelope was built
  std::string reason;         ///< why not, when !ok
  double voxel = 0.0;         ///< voxel size used (absolute)
  double closing_radius = 0.0; ///< r, in voxels
  std::size_t triangles = 0;  ///< triangles of the extracted surface, before decimation
  long genus = 0;             ///< genus of the result (summed over its components)
  std::size_t components = 0;
};

/** \brief The envelope of points (see the file documentation).
  * \param[in] points finite data points
  * \param[in] spacing their median nearest-neighbour distance (0: unknown)
  * \throw InvalidInputError on bad parameters or non-finite points; a data set that encloses no
  *        volume (a single view, a plane) gives ok = false, not an exception */
Envelope buildEnvelope(const std::vector<Vec3>& points, double spacing, const EnvelopeParams& params = {});

/** \brief Remove edges (removeEdge(), topology kept) between the smallest faces until the mesh has
  *  at most target vertices or no edge can be removed; degrees are equalised by exchanges after
  *  every removal. Each pass's candidates are gathered and sorted on threads (0: OpenMP's default);
  *  the removals themselves run in order on one. \return the number of vertices removed. */
std::size_t decimate(SimplexMesh& mesh, std::size_t target, int threads = 1);

} // namespace pcl_simplex
