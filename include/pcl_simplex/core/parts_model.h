/**
 * \file parts_model.h
 * \brief Models built from parts (Delingette 1994, §4.4): meshes fitted separately to parts of one
 *        object are connected by T4 into one mesh, and a last fit on all the data smooths the
 *        junctions.
 *
 * reconstructFromParts() runs:
 *  1. **parts**: each part (a subset of the points, e.g. a finger) is fitted on its own by
 *     reconstructSurface() from a geodesic sphere (a part is cut out of a surface, so its points
 *     enclose no volume and have no envelope) into a closed mesh, with a share of the vertex budget
 *     equal to its share of the points. Across the cut, where the part's data ends, the closed mesh
 *     spans a membrane with no data of its own (a cut zone, facesAwayFromData());
 *  2. **contacts**: two parts meet where their points are neighbours (partContacts()). The contacts
 *     with the most points that join parts not joined yet are kept (a spanning forest: no junction
 *     closes a loop, so joined parts keep the sum of their genera);
 *  3. **join**: the part meshes are kept in one SimplexMesh (appendMesh()). For each contact kept, the cut zone of each of its two parts nearest the contact is opened
 *     into a hole (openZones(), end_contours.h; with what the zone encloses, and pieces the opening
 *     cuts off are dropped) and the two holes are connected into a tube (T4, connect(),
 *     topology_cut.h). The tube, one band of faces as long as the gap between the rims, is split
 *     across (splitFace()) to the rims' edge length and smoothed (its vertices moved to the mean of
 *     their neighbours);
 *  4. **whole**: the joined mesh is the initial mesh of reconstructSurface() on all the points. Its
 *     approach, rigid (ApproachParams::rigidity rings), smooths away the crease of each junction
 *     (a normal and curvature discontinuity) before the levels, adaptation and clean-up refit it.
 *
 * Limits: a part is started from a sphere, which suits parts deeper than their cut is wide (a
 * finger, a limb); a part that is a wide shallow bowl (a hemisphere cut off a sphere) is fitted as
 * a lens, off its data, its cut zone is not found and the joint fails (Junction::problem).
 */
#pragma once

#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief One part of the object: the indices of its points in the whole cloud. */
struct Part
{
  std::string name;
  std::vector<std::uint32_t> indices;
};

/** \brief Where two parts of the data meet: the points of each within reach of the other's. */
struct PartContact
{
  std::uint32_t a = 0, b = 0;   ///< the parts, a < b
  std::size_t points = 0;       ///< points of a near b plus points of b near a
  Vec3 centre{0, 0, 0};         ///< their mean
};

/** \brief The contacts between parts: points of part a with a point of part b within
  *  reach x max(spacing a, spacing b), and the other way round; pairs with fewer than min_points
  *  such points are left out. Sorted by decreasing points (ties: by a, then b).
  * \param[in] part_points the points of each part
  * \param[in] queries an index of each part's points
  * \param[in] spacing the median point spacing of each part */
std::vector<PartContact> partContacts(const std::vector<std::vector<Vec3>>& part_points,
                                      const std::vector<const ClosestPointQuery*>& queries,
                                      const std::vector<double>& spacing, double reach, std::size_t min_points);

/** \brief One joint between two parts, as reconstructFromParts() made it (or could not). */
struct Junction
{
  PartContact contact;
  std::size_t vertices = 0;  ///< vertices of the tube's contour (the two rims merged), 0 if not connected
  std::string problem;       ///< why the parts stayed apart ("" when connected)
};

/** \brief Parameters of reconstructFromParts(). */
struct PartsParams
{
  /** \brief The fit of each part. Its max_vertices is replaced by the part's share of
    *  parts_budget x whole.max_vertices (kBaseVertices when that is 0; its share of the points), at
    *  least twice the initial sphere; it starts from a sphere and stays closed
    *  (cleanup.open_missing 0) whatever is set here (see the file documentation). With threads
    *  0 (all) or more than 1, that many parts are fitted side by side, one thread each. */
  ReconstructionParams part;
  /** \brief Share of whole.max_vertices the parts' fits divide among themselves by their points,
    *  (0, 1]; the rest is left to the whole fit's adaptive refinement. */
  double parts_budget = 0.5;
  /** \brief The last fit, on all the points, from the joined mesh (a max_vertices given is raised to
    *  the joined mesh's vertex count when below it; 0 chooses it from the data, reconstruction.h). */
  ReconstructionParams whole;
  /** \brief Two parts meet where their points come within contact_distance x their median point
    *  spacing (partContacts()), (0, 100]: across a cut, neighbours are one spacing apart. */
  double contact_distance = 2.0;
  /** \brief ... at at least contact_points points, >= 1. */
  int contact_points = 10;
  /** \brief A part's cut zones: its faces with no point of the part within cut_distance x the part's
    *  median point spacing (facesAwayFromData(), with part.cleanup's min_region and void_ratio),
    *  (0, 1000]. */
  double cut_distance = 3.0;
  /** \brief A contact's zone on a part is the cut zone whose rim centre is nearest the contact's
    *  centre, within zone_reach x the rim's mean radius, (0, 100]. */
  double zone_reach = 2.0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Result of reconstructFromParts(). */
struct PartsResult
{
  /** \brief The fitted parts, one component per part (before joining), in the order given. */
  SimplexMesh parts;
  /** \brief The fit of each part (its mesh moved into parts, so empty here). */
  std::vector<ReconstructionResult> part_fits;
  /** \brief Vertices of each fitted part. */
  std::vector<std::size_t> part_vertices;
  std::size_t cut_zones = 0; ///< zones of the parts with no data of their own (the cuts, and any others)
  std::size_t pieces_dropped = 0; ///< pieces the openings cut off (under a tenth of the smallest part)
  /** \brief The contacts chosen to join the parts (a spanning forest of the contact graph, most
    *  points first), each connected or with the reason it was not. */
  std::vector<Junction> junctions;
  /** \brief The joined mesh the last fit started from. */
  SimplexMesh joined;
  /** \brief The last fit; whole.mesh is the model. */
  ReconstructionResult whole;
  bool cancelled = false;
};

/** \brief Fit the parts, join them and refit the whole (see the file documentation).
  * \param[in] points the whole object's points (all of them enter the last fit, also those in no part)
  * \param[in] parts at least one part, each with at least kMinFitPoints indices into points (parts
  *            may overlap)
  * \param[in] inputs progress (reported by every fit, parts first), index factory and intersection
  *            search, passed to every fit; its initial mesh and fixed query must be unset
  * \throws InvalidInputError for an empty part list, a part with too few points or an index out of
  *         range, and parameters out of range. */
PartsResult reconstructFromParts(const std::vector<Vec3>& points, const std::vector<Part>& parts,
                                 const PartsParams& params = {}, const ReconstructionInputs& inputs = {});

} // namespace pcl_simplex
