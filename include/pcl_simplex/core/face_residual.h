/**
 * \file face_residual.h
 * \brief How far the fitted surface departs from the data between the vertices.
 *
 * The external force attracts the vertices to their targets (the mean of the k nearest points), so
 * the vertices say little about how well the surface fits; the faces' points do. The residual of a
 * face is the distance, along the face's normal, from its point (the point of its fan in the
 * output, triangulation.h) to that point's target: the fit's own error there plus the target's
 * noise, which for data of noise deviation s averaged over k points is about s / sqrt(k). Along the
 * normal, so that the sideways offset of a sparse sample's closest point does not count.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangulation.h>

#include <cstddef>
#include <vector>

namespace pcl_simplex {

/** \brief faceResiduals()'s answer. */
struct FaceResiduals
{
  /** \brief By face slot: the residual, or -1 for dead and boundary faces and faces with no data
    *  point within the search distance. */
  std::vector<double> by_face;
  std::size_t measured = 0; ///< faces with a residual
  double rms = 0.0;         ///< root mean square of the measured residuals (0 when none)
};

/** \brief Residual of every surface face of mesh (file documentation).
  * \param[in] query the data
  * \param[in] k points averaged by the target (the external force's k), >= 1
  * \param[in] max_distance a face whose point has no data point within it gets no residual, > 0
  * \param[in] where the faces' points; on_surface as for facePoint()
  * \param[in] max_faces 0 measures every face; else every n-th surface face (in slot order), n the
  *            smallest that measures at most max_faces, the others get -1 (an RMS over 2,000
  *            faces is within a few per cent of the whole mesh's)
  * \throw InvalidInputError when k is 0 or max_distance is not positive */
FaceResiduals faceResiduals(const SimplexMesh& mesh, const ClosestPointQuery& query, std::size_t k, double max_distance,
                            FacePoints where = FacePoints::OnSurface, FaceProperty<std::uint8_t> on_surface = {},
                            int threads = 0, std::size_t max_faces = 0);

} // namespace pcl_simplex
