/**
 * \file adaptation.h
 * \brief Mesh adaptivity (Delingette 1994, §4): curvature-adapted reference metrics, the face
 *        refinement criterion, face splitting with on-surface placement, refinement passes and
 *        an optional coarsening pass.
 *
 * Typical loop (the caller owns the deformation):
 * \code
 *   Deformer deformer(mesh);
 *   for (int pass = 0; pass < max_passes; ++pass) {
 *     for (int it = 0; it < iterations; ++it) {
 *       if (it % 10 == 0) adaptReferenceMetrics(mesh, deformer.geometry(), gamma);
 *       deformer.step();
 *     }
 *     computeGeometry(mesh, g);
 *     const auto c = refinementCriterion(mesh, g, deformer.dataDistance(), D);
 *     if (refine(mesh, c, threshold, max_vertices).faces_split == 0) break;
 *   }
 * \endcode
 *
 * ## New elements
 * Topology changes create vertices and faces through SimplexMesh::addVertex()/addFace(), which
 * recycle dead slots and give them every property's default (property.h): the solver state of a
 * new vertex is therefore "at rest, uniform reference metrics, weights 1" (solver_state.h) with no
 * call from the caller, and the Deformer notices the change through SimplexMesh::revision().
 * Exchanges done by splitFace()/refine()/equalizeFaceDegrees() also move the two endpoints of each
 * exchanged edge (see equalizeFaceDegrees()); those vertices keep their slots and properties.
 */
#pragma once

#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <array>
#include <cstdint>
#include <vector>

namespace pcl_simplex {

// ---------------------------------------------------------------------------------------------
// Reference metrics (§4.1)
// ---------------------------------------------------------------------------------------------

/** \brief Lower bound of every reference metric parameter (Delingette 1994, §4.1). */
constexpr double kMinReferenceEps = 0.05;
/** \brief Upper bound of every reference metric parameter (Delingette 1994, §4.1). */
constexpr double kMaxReferenceEps = 0.833;

/** \brief Euclidean projection of eps onto {sum = 1, kMinReferenceEps <= eps_k <= kMaxReferenceEps}:
  * eps_k + tau clamped to the bounds, with the shift tau found by bisection so that the sum is 1
  * (to 1e-15). Non-finite entries are treated as 1/3. This is "clamp and renormalise" done so that
  * both the bounds and the sum hold exactly. */
std::array<double, 3> projectReferenceMetrics(const std::array<double, 3>& eps);

/** \brief Move the reference metrics toward Delingette's curvature-adapted target (§4.1, eqs 8-9).
  *
  * For every live vertex i that is not a contour vertex and whose geometry is not degenerate,
  * with |H_k| the absolute mean curvature of neighbour k (CCW slot order) and
  * |Hbar_i| = (|H_1| + |H_2| + |H_3|) / 3:
  * \code
  *   delta_k = (|H_k| - |Hbar_i|) / max(|H_i|, 1e-9 / l)     (eq. 8; l = mean edge length of the mesh)
  *   eps*_k  = 1/3 + gamma delta_k                             (sum_k eps*_k = 1)
  *   eps~_k <- project(eps~_k + (eps*_k - eps~_k) / 2)         (eq. 9, projectReferenceMetrics)
  * \endcode
  * The division by |H_i| is the paper's: a vertex flatter than its neighbours migrates strongly
  * toward the more curved ones. **Guard for |H_i| -> 0:** the floor 1e-9 / l (a curvature radius
  * of 1e9 edge lengths) keeps the quotient finite, and the projection onto
  * [kMinReferenceEps, kMaxReferenceEps] bounds whatever it gives, so a flat vertex among curved
  * ones gets the bounds' most extreme metrics, never NaN; a flat neighbourhood (all H = 0) gives
  * delta = 0 exactly, so plane patches keep eps*_k = 1/3.
  *
  * eps~_k multiplies neighbour k in the tangential force ("v:reference_eps" of solver_state.h), so
  * a larger eps~_k pulls the vertex toward the more curved neighbour k: vertices concentrate where
  * |H| is large. Contour vertices (touching a boundary face), vertices flagged
  * kDegenerateNeighbors and dead slots keep their values.
  *
  * \param[in,out] mesh the mesh; its "v:reference_eps" property is updated (added if missing)
  * \param[in] geometry computeGeometry(mesh, geometry) of the current positions
  * \param[in] gamma adaptation gain, in [0, 1] (paper: 0.03 - 0.25). gamma == 0 disables the
  *            adaptation: the metrics are left exactly at their values.
  * \throw InvalidInputError when gamma is out of range or geometry is smaller than the vertex capacity. */
void adaptReferenceMetrics(SimplexMesh& mesh, const SimplexGeometry& geometry, double gamma);

// ---------------------------------------------------------------------------------------------
// Refinement criterion (§4.2)
// ---------------------------------------------------------------------------------------------

/** \brief Weights of the three dimensionless coefficients of the refinement criterion. */
struct RefinementWeights
{
  /** \brief Multiplies |total Gaussian curvature| of the face (steradians). With 10, a face whose
    *  normals span 0.1 sr (about 1/126 of a sphere) counts like a face one D away from the data. */
  double curvature = 10.0;
  /** \brief Multiplies (distance to the closest data point) / D. */
  double distance = 1.0;
  /** \brief Multiplies (elongation - 1). */
  double elongation = 1.0;
  /** \brief distance / D is capped at this value (beyond the deformer's cutoff data are ignored anyway). */
  double max_distance_ratio = 10.0;
  /** \brief The elongation is capped at this value (degenerate, needle-like faces). */
  double max_elongation = 10.0;
};

/** \brief Elongation of face f: sqrt(lambda_max / lambda_min) of the 2x2 covariance of its vertices
  * projected on the face plane (the plane of its area vector). 1 for a regular polygon, >= 1 always;
  * capped at max_elongation (returned for a degenerate face). */
double faceElongation(const SimplexMesh& mesh, FaceId f, double max_elongation = 10.0);

/** \brief Refinement criterion of one face (area units); 0 for boundary faces.
  *
  * \code
  *   c_f = A_f * [ (1 + w_k |K_f|) (1 + w_d min(delta_f / D, cap)) (1 + w_e (e_f - 1)) - 1 ]
  * \endcode
  * A_f = faceArea(), K_f = faceGaussCurvature() (total curvature, dimensionless), delta_f = the
  * largest distance to data among the face's vertices with a distance >= 0 (0 when none has data,
  * when vertex_distance is empty or D <= 0), e_f = faceElongation().
  *
  * Why this form: the paper multiplies the area by three dimensionless coefficients; a literal
  * product would give 0 to a flat face however far it is from the data (and to any face that fits
  * the data), so each coefficient is shifted to (1 + term), which is 1 when there is nothing to
  * refine, and 1 is subtracted from the product. A flat, well fitted, round face therefore scores
  * exactly 0, any single cause gives area x term, and causes reinforce each other (a curved face far
  * from the data scores more than the sum). The score is an area, so a threshold in area units
  * stops the refinement: splitting halves A_f and, on a smooth surface, also |K_f|. The maximum
  * over the vertices (not the mean) makes a face that is only partly off the data count fully. */
double faceRefinementCriterion(const SimplexMesh& mesh, const SimplexGeometry& geometry, FaceId f,
                               const std::vector<double>& vertex_distance, double D,
                               const RefinementWeights& weights = {});

/** \brief faceRefinementCriterion() of every face, by face slot (0 for dead and boundary faces).
  * \param[in] vertex_distance per vertex slot, distance to the closest data point, -1 = none
  *            (Deformer::dataDistance()); may be empty
  * \throw InvalidInputError when geometry is smaller than the vertex capacity. */
std::vector<double> refinementCriterion(const SimplexMesh& mesh, const SimplexGeometry& geometry,
                                        const std::vector<double>& vertex_distance, double D,
                                        const RefinementWeights& weights = {});

/** \brief Optional restriction of refine()/coarsen() to a part of the mesh. Default: everything. */
struct RefinementRegion
{
  /** \brief A face property of the mesh, non-zero = inside; an invalid handle = no mask. New faces
    *  (made during a pass) take the property's default. */
  FaceProperty<std::uint8_t> face_mask;
  /** \brief When true, only faces whose centroid lies in [box_min, box_max] are inside. */
  bool use_box = false;
  Vec3 box_min{0.0, 0.0, 0.0};
  Vec3 box_max{0.0, 0.0, 0.0};
  /** \brief True when the live face f is inside the region (both mask and box, when set). */
  bool contains(const SimplexMesh& mesh, FaceId f) const;
};

/** \brief Number of live surface faces in region whose criterion exceeds threshold (faces with no
  * entry in criterion count as 0). Refinement has converged when this is 0. */
std::size_t countFacesAbove(const SimplexMesh& mesh, const std::vector<double>& criterion, double threshold,
                            const RefinementRegion& region = {});

// ---------------------------------------------------------------------------------------------
// Placement, split, degree equalisation
// ---------------------------------------------------------------------------------------------

/** \brief Point of the local surface "above" the midpoint of edge(d), used for new vertices.
  *
  * Surface edge: with u, w the endpoints, m = (u + w) / 2, r = |w - u| / 2, n = normalised sum of
  * the endpoints' neighbour-plane normals and H the median of the signed mean curvatures of u, w
  * and their four other neighbours (the "interpolated H"; the median because the discrete H of one
  * vertex is ill-conditioned when it lies nearly in its neighbour plane, as a vertex just inserted
  * on an edge does, and one wrong value must not decide the height):
  * \code
  *   x = m + L(r, 0, asin(clamp(r H, -1, 1))) n,     L(r, 0, phi) = r tan(phi / 2)
  * \endcode
  * i.e. the midpoint of the circular arc of curvature H through u and w (lFunction() with the foot at
  * the centre of the circle of diameter uw): exact on a sphere, signed (concave regions are lifted
  * inward), flat midpoint on a plane. Along directions of non-umbilic surfaces it uses the mean instead
  * of the normal curvature (an approximation). Falls back to m when both normals are degenerate.
  *
  * Contour edge (a boundary face on one side): the midpoint of the arcs of the circles through the
  * edge and its previous / next contour vertex (circumcircle()), averaged; m for straight contours. */
Vec3 edgeMidpointOnSurface(const SimplexMesh& mesh, DartId d);

/** \brief Refine face f by one insertEdge() and return the two new vertices (empty when f is dead
  * or a boundary face).
  *
  * Choice of the cut: among the dart pairs (a, b = faceNext^j(a)) with j = floor(k / 2) (k = deg f),
  * so that the two halves get floor(k/2) + 2 and ceil(k/2) + 2 vertices (a hexagon becomes two
  * pentagons, a square two squares, a triangle a triangle and a square), take the pair minimising
  * |m_a - m_b| (1 + 0.1 (n_a + n_b - 12)) / beta: the shortest cut, i.e. across the long axis of an
  * elongated face, preferring cut edges whose far faces (which gain a vertex) have low degree n
  * (boundary faces count as 6; a far face shared by both edges is penalised), and halves of equal
  * area: beta = min(A_1, A_2) / (A_1 + A_2) in [0, 1/2] for the two halves projected on the face
  * plane, so a cut running along a side made of collinear edges (beta ~ 0) is never chosen. New vertices are
  * placed with edgeMidpointOnSurface(). When equalize is true, equalizeFaceDegrees() then runs on the
  * faces touched by the split (this is how small faces, k < 5, are refined without accumulating
  * triangles and squares: "insert into the face and let exchanges equalise"). */
std::vector<VertexId> splitFace(SimplexMesh& mesh, FaceId f, bool equalize = true);

/** \brief Greedy edge exchanges on the edges of the given faces (and of the faces they touch) that
  * decrease sum_f (deg f - 6)^2, i.e. with n1 + n2 - n3 - n4 > 2 (exchangeDegreeGain() < 0), best
  * first, at most max_exchanges. Terminates because the integer energy strictly decreases.
  *
  * Each exchanged edge p - q is re-placed so that it crosses its new faces. With n the normalised sum
  * of the vertex normals of p and q, H the median curvature of edgeMidpointOnSurface() and arc(X, Y) =
  * (X + Y) / 2 + L(|XY| / 2, 0, asin(H |XY| / 2)) n the midpoint of the arc of curvature H between X
  * and Y (the rule of edgeMidpointOnSurface()): S = arc(p, q), p <- arc(S, arc(p1, q2)),
  * q <- arc(S, arc(p2, q1)) (p1, q2 the new outer neighbours of p, p2, q1 those of q). On a regular
  * planar layout this is the exact dual flip; on a sphere the new points stay on it (the normal's
  * tilt only enters through the small arc heights).
  * \param[out] touched when not null, receives the faces whose cycle changed (may repeat)
  * \return the number of exchanges done. */
std::size_t equalizeFaceDegrees(SimplexMesh& mesh, const std::vector<FaceId>& faces, std::size_t max_exchanges = 8,
                                std::vector<FaceId>* touched = nullptr);

// ---------------------------------------------------------------------------------------------
// Refinement and coarsening passes
// ---------------------------------------------------------------------------------------------

/** \brief What one refine() pass did. */
struct RefineResult
{
  std::vector<VertexId> new_vertices; ///< every vertex created (2 per split); slots may be recycled
  std::size_t faces_above = 0;        ///< candidate faces (criterion > threshold, in region) at the start
  std::size_t faces_split = 0;        ///< splitFace() calls done
  std::size_t exchanges = 0;          ///< equalising exchanges done
  bool vertex_limit_reached = false;  ///< a candidate was left because of max_vertices
};

/** \brief Where refine() puts what it adds. */
enum class SplitPlacement
{
  /** New vertices with edgeMidpointOnSurface(), face degrees equalised by exchanges (splitFace()
    * with equalize), which move the exchanged edges' endpoints sideways. */
  Surface,
  /** New vertices at the edges' midpoints and no exchange: no vertex moves, so a mesh whose vertices
    * move only along a view's rays (DeformationParams::along_rays) keeps every face's image over the
    * view convex, and the mesh a height field over it. */
  Chord
};

/** \brief One refinement pass: split every face of region whose criterion exceeds threshold, in
  * decreasing criterion order, with splitFace(). criterion is by face slot at call time (stale after
  * the first split): faces changed earlier in the same pass (split, across a split, touched by an
  * exchange, or created) are skipped and left to the next pass, after the caller has deformed and
  * recomputed the criterion. Never lets numVertices() exceed max_vertices (a split adds 2).
  * Terminates: at most one split per candidate face; over passes, faces shrink and max_vertices caps
  * the total. */
RefineResult refine(SimplexMesh& mesh, const std::vector<double>& criterion, double threshold, std::size_t max_vertices,
                    const RefinementRegion& region = {}, SplitPlacement placement = SplitPlacement::Surface);

/** \brief Optional coarsening pass (removeEdge) in flat, well-fitted regions: removes edges whose two
  * side faces are in region, are surface faces, and satisfy c_1 + c_2 < threshold (hysteresis: the
  * merged face should not be re-refined by the same threshold), whose far faces are surface faces
  * (contours keep their resolution), for which canRemoveEdge() holds and the face-degree energy
  * sum (deg - 6)^2 does not increase. Lowest c_1 + c_2 first; faces changed earlier in the pass are
  * skipped; numVertices() never drops below min_vertices.
  * \return the number of edges removed (each removes 2 vertices). */
std::size_t coarsen(SimplexMesh& mesh, const std::vector<double>& criterion, double threshold, std::size_t min_vertices,
                    const RefinementRegion& region = {});

} // namespace pcl_simplex
