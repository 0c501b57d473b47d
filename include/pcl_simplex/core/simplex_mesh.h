/**
 * \file simplex_mesh.h
 * \brief Connectivity and positions of a 2-simplex mesh (no PCL, no Eigen).
 *
 * ## Encoding
 *
 * Every vertex has exactly three neighbours. A directed edge ("dart") is computed from its
 * vertex and slot, so the only stored connectivity relation is the twin involution:
 *
 * \code
 *   dart d = 3 v + i            (i in {0,1,2}): the directed edge v -> neighbor(v, i)
 *   vertexOf(d) = d / 3         slotOf(d) = d % 3
 *   rotCcw(d)   = 3 (d/3) + (d%3 + 1) % 3    next spoke around v, CCW seen from outside
 *   rotCw(d)    = 3 (d/3) + (d%3 + 2) % 3    previous spoke
 *   twin(d)     = twin_[d]                   the dart w -> v of the same edge
 *   faceNext(d) = rotCw(twin(d))             walks the face on the LEFT of d, CCW from outside
 * \endcode
 *
 * \code
 *            n1
 *              \        face(3v+0) lies between spokes n0 and n1,
 *       f1      v ----- n0      face(3v+1) between n1 and n2, face(3v+2) between n2 and n0.
 *              / f2     normal(v) ~ (p[n1] - p[n0]) x (p[n2] - p[n0]) points outward.
 *            n2
 * \endcode
 *
 * The neighbour order *is* the orientation: it is set by the builders and kept by every
 * operator; it is never repaired from normals. Because a rotation system always defines an
 * oriented surface, combinatorial orientation is consistent by construction.
 *
 * ## Open meshes (boundaries)
 *
 * A hole is a face flagged as **boundary** (PMP/geometry-central style boundary loops stored as
 * faces). Its cycle is the boundary contour. The twin relation therefore stays a fixed-point-free
 * involution on every live dart, every vertex keeps exactly three neighbours (a contour vertex has
 * two neighbours on the contour and one towards the interior), and operators need no special
 * cases for missing darts. Counting: F = surface (non-boundary) faces, b = boundary faces, and
 * V - E + F = sum over components of (2 - 2 g) - b.
 *
 * ## Deletion
 *
 * Removed vertices and faces are tombstoned (alive flag cleared) and their slots recycled by later
 * additions; iteration skips them. compact() renumbers densely and returns the old -> new maps.
 *
 * ## Properties
 *
 * Per-element data lives in named properties attached to the mesh (property.h): vertex
 * properties ("v:..."), face properties ("f:...") and dart properties ("d:...", three per vertex
 * slot). The mesh keeps them in step: addVertex()/addFace() give a new or recycled slot each
 * property's default value (a vertex's three darts too), compact() moves values with their
 * elements, and every topology operator is built on these primitives, so no operator, present or
 * future, can leave a property out of step. The sizes equal vertexCapacity(), faceCapacity() and
 * 3 x vertexCapacity() at all times (checked by validate()).
 *
 * ## Revision
 *
 * revision() changes with every change of connectivity (never with positions alone) and is
 * unique across all meshes of the process, so a cache of derived connectivity data (rigidity
 * neighbourhoods, contour slots) stamped with it is valid exactly while the revision is the same.
 *
 * ## Invariants (checked by validate())
 *  1. twin is an involution without fixed points on live darts, and maps live darts to live darts;
 *  2. no loops, and the three neighbours of a vertex are distinct;
 *  3. every live dart lies in exactly one face orbit; dartFace_ and faceDart_ agree with the orbits;
 *     every face has >= 3 darts and visits a vertex at most once;
 *  4. a vertex touches at most one boundary face;
 *  5. V - E + F = 2 C - 2 g - b with an integer genus g >= 0 (C = connected components).
 */
#pragma once

#include <pcl_simplex/core/property.h>
#include <pcl_simplex/core/types.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief Handle of a vertex property (see property.h). */
template <class T>
using VertexProperty = Property<VertexId, T>;
/** \brief Handle of a face property. */
template <class T>
using FaceProperty = Property<FaceId, T>;
/** \brief Handle of a dart property. */
template <class T>
using DartProperty = Property<DartId, T>;

/** \brief Old -> new index maps returned by SimplexMesh::compact() (kInvalidIndex for removed). */
struct IndexMaps
{
  std::vector<std::uint32_t> vertex;
  std::vector<std::uint32_t> face;
};

/** \brief A 2-simplex mesh: positions plus a rotation system, in flat arrays. */
class SimplexMesh
{
public:
  SimplexMesh() = default;

  /** \brief Build from positions and a neighbour table.
    * \param[in] positions one position per vertex
    * \param[in] neighbors for each vertex its three neighbours, counter-clockwise seen from outside
    * \param[in] boundary_seeds for each hole, one directed edge (v, neighbour slot) whose left face
    *            is the hole; may be empty for closed meshes
    * \throw TopologyError when the table is not symmetric (w in N(v) iff v in N(w)) or has loops. */
  static SimplexMesh fromNeighbors(const std::vector<Vec3>& positions,
                                   const std::vector<std::array<std::uint32_t, 3>>& neighbors,
                                   const std::vector<std::array<std::uint32_t, 2>>& boundary_seeds = {});

  // ---- counts -----------------------------------------------------------------------
  /** \brief Number of live vertices. */
  std::size_t numVertices() const { return num_vertices_; }
  /** \brief Number of live edges (3 V / 2). */
  std::size_t numEdges() const { return 3 * num_vertices_ / 2; }
  /** \brief Number of live faces, boundary faces included. */
  std::size_t numFaces() const { return num_faces_; }
  /** \brief Number of live boundary faces (holes). */
  std::size_t numBoundaryFaces() const { return num_boundary_faces_; }
  /** \brief Number of live surface (non-boundary) faces. */
  std::size_t numSurfaceFaces() const { return num_faces_ - num_boundary_faces_; }
  /** \brief Size of the vertex arrays, dead slots included (loop bound for flat-array code). */
  std::size_t vertexCapacity() const { return position_.size(); }
  /** \brief Size of the face arrays, dead slots included. */
  std::size_t faceCapacity() const { return face_dart_.size(); }
  /** \brief True when no boundary face exists. */
  bool isClosed() const { return num_boundary_faces_ == 0; }

  // ---- darts --------------------------------------------------------------------------
  static constexpr DartId dart(VertexId v, int slot) { return DartId(3 * v.idx() + static_cast<std::uint32_t>(slot)); }
  static constexpr VertexId vertexOf(DartId d) { return VertexId(d.idx() / 3); }
  static constexpr int slotOf(DartId d) { return static_cast<int>(d.idx() % 3); }
  static constexpr DartId rotCcw(DartId d) { return DartId(3 * (d.idx() / 3) + (d.idx() % 3 + 1) % 3); }
  static constexpr DartId rotCw(DartId d) { return DartId(3 * (d.idx() / 3) + (d.idx() % 3 + 2) % 3); }
  DartId twin(DartId d) const { return DartId(twin_[d.idx()]); }
  /** \brief Next dart of the face on the left of d (CCW seen from outside). */
  DartId faceNext(DartId d) const { return rotCw(twin(d)); }
  /** \brief Previous dart of the face on the left of d. */
  DartId facePrev(DartId d) const { return twin(rotCcw(d)); }
  /** \brief Head vertex of dart d (the neighbour it points to). */
  VertexId headOf(DartId d) const { return vertexOf(twin(d)); }
  /** \brief True when d is a dart of a live vertex with a live twin and a live face (any value of
    *  d is accepted, also out of range or unset). */
  bool isLiveDart(DartId d) const;
  /** \brief Face on the left of dart d. */
  FaceId faceOf(DartId d) const { return FaceId(dart_face_[d.idx()]); }

  // ---- vertices -----------------------------------------------------------------------
  bool isAlive(VertexId v) const { return v.idx() < vertex_alive_.size() && vertex_alive_[v.idx()] != 0; }
  const Vec3& position(VertexId v) const { return position_[v.idx()]; }
  void setPosition(VertexId v, const Vec3& p) { position_[v.idx()] = p; }
  /** \brief Flat position array (dead slots included), for solver loops. */
  const std::vector<Vec3>& positions() const { return position_; }
  std::vector<Vec3>& positions() { return position_; }
  /** \brief Neighbour i of v, i in {0,1,2}, in CCW order. */
  VertexId neighbor(VertexId v, int i) const { return vertexOf(DartId(twin_[3 * v.idx() + static_cast<std::uint32_t>(i)])); }
  std::array<VertexId, 3> neighbors(VertexId v) const { return {neighbor(v, 0), neighbor(v, 1), neighbor(v, 2)}; }
  /** \brief Face between spokes i and i+1 of v. */
  FaceId vertexFace(VertexId v, int i) const { return FaceId(dart_face_[3 * v.idx() + static_cast<std::uint32_t>(i)]); }
  /** \brief Slot of neighbour w in v's neighbour list, or -1. */
  int slotOfNeighbor(VertexId v, VertexId w) const;
  /** \brief True when v touches a boundary face. */
  bool isBoundaryVertex(VertexId v) const;

  // ---- faces --------------------------------------------------------------------------
  bool isAlive(FaceId f) const { return f.idx() < face_alive_.size() && face_alive_[f.idx()] != 0; }
  bool isBoundary(FaceId f) const { return face_boundary_[f.idx()] != 0; }
  /** \brief Some dart of f (f on its left). */
  DartId faceDart(FaceId f) const { return DartId(face_dart_[f.idx()]); }
  /** \brief Number of darts (= vertices) of f, O(1): counted when the face's cycle was last
    *  assigned (assignFace(), which every operator calls on the faces it changes). */
  int faceDegree(FaceId f) const { return static_cast<int>(face_degree_[f.idx()]); }
  /** \brief faceDegree() counted by walking the cycle (for the validator). */
  int walkedFaceDegree(FaceId f) const;
  class FaceCycle;
  /** \brief The darts of f in CCW order starting at faceDart(f), as a range that allocates
    *  nothing (it walks faceNext() faceDegree(f) times): for loops over every face of a mesh. */
  FaceCycle faceCycle(FaceId f) const;
  /** \brief The darts of f in CCW order starting at faceDart(f). */
  std::vector<DartId> faceDarts(FaceId f) const;
  /** \brief The vertices of f in CCW order (seen from outside). */
  std::vector<VertexId> faceVertices(FaceId f) const;

  // ---- iteration ----------------------------------------------------------------------
  template <class Handle>
  class Range;
  Range<VertexId> vertices() const;
  Range<FaceId> faces() const;

  // ---- properties ---------------------------------------------------------------------
  /** \brief Add a vertex property; its slots hold default_value. \throw InvalidInputError when the
    *  name is taken. */
  template <class T>
  VertexProperty<T> addVertexProperty(const std::string& name, const T& default_value = T())
  {
    return VertexProperty<T>(addTo<T>(vertex_props_, name, default_value));
  }
  /** \brief The vertex property called name with values of type T; an invalid handle if none. */
  template <class T>
  VertexProperty<T> getVertexProperty(const std::string& name) const
  {
    return VertexProperty<T>(vertex_props_.get<T>(name));
  }
  /** \brief The vertex property called name, added with default_value if it does not exist.
    *  \throw InvalidInputError when the name exists with another value type. */
  template <class T>
  VertexProperty<T> vertexProperty(const std::string& name, const T& default_value = T())
  {
    return VertexProperty<T>(getOrAdd<T>(vertex_props_, name, default_value));
  }
  template <class T>
  void removeVertexProperty(VertexProperty<T>& p)
  {
    vertex_props_.remove(p.array());
    p = VertexProperty<T>();
  }
  /** \brief Face properties, as the vertex properties. */
  template <class T>
  FaceProperty<T> addFaceProperty(const std::string& name, const T& default_value = T())
  {
    return FaceProperty<T>(addTo<T>(face_props_, name, default_value));
  }
  template <class T>
  FaceProperty<T> getFaceProperty(const std::string& name) const
  {
    return FaceProperty<T>(face_props_.get<T>(name));
  }
  template <class T>
  FaceProperty<T> faceProperty(const std::string& name, const T& default_value = T())
  {
    return FaceProperty<T>(getOrAdd<T>(face_props_, name, default_value));
  }
  template <class T>
  void removeFaceProperty(FaceProperty<T>& p)
  {
    face_props_.remove(p.array());
    p = FaceProperty<T>();
  }
  /** \brief Dart properties (three slots per vertex slot), as the vertex properties. */
  template <class T>
  DartProperty<T> addDartProperty(const std::string& name, const T& default_value = T())
  {
    return DartProperty<T>(addTo<T>(dart_props_, name, default_value));
  }
  template <class T>
  DartProperty<T> getDartProperty(const std::string& name) const
  {
    return DartProperty<T>(dart_props_.get<T>(name));
  }
  template <class T>
  DartProperty<T> dartProperty(const std::string& name, const T& default_value = T())
  {
    return DartProperty<T>(getOrAdd<T>(dart_props_, name, default_value));
  }
  template <class T>
  void removeDartProperty(DartProperty<T>& p)
  {
    dart_props_.remove(p.array());
    p = DartProperty<T>();
  }
  /** \brief The containers themselves (names, sizes; for the validator and for builders that
    *  carry properties from one mesh to another). */
  const PropertyContainer& vertexProperties() const { return vertex_props_; }
  const PropertyContainer& faceProperties() const { return face_props_; }
  const PropertyContainer& dartProperties() const { return dart_props_; }
  /** \brief Give this mesh the property arrays of source (names, types, defaults), each slot
    *  carrying the value of its parent in source: vertex_parent[v] (a vertex id of source, or
    *  kInvalidIndex for the default), face_parent[f] likewise; dart slots carry the darts of the
    *  parent vertex when carry_darts (same slot order), the default otherwise. Replaces the
    *  properties this mesh had. Used by the operators that build a new mesh from an old one. */
  void inheritProperties(const SimplexMesh& source, const std::vector<std::uint32_t>& vertex_parent,
                         const std::vector<std::uint32_t>& face_parent, bool carry_darts = false);

  /** \brief Changes with every change of connectivity; unique across meshes (see the file doc). */
  std::uint64_t revision() const { return revision_; }

  // ---- low-level mutation (used by builders and topology operators) -------------------
  /** \brief Add a vertex with unset darts (twin = kInvalidIndex); reuses a dead slot. */
  VertexId addVertex(const Vec3& p);
  /** \brief Tombstone v. Its darts must no longer be referenced by live darts. */
  void removeVertex(VertexId v);
  /** \brief Pair darts a and b as twins. */
  void setTwin(DartId a, DartId b);
  /** \brief Create a face whose orbit is that of dart d and assign all its darts to it. */
  FaceId addFace(DartId d, bool boundary = false);
  /** \brief Tombstone f (its darts must be reassigned by the caller). */
  void removeFace(FaceId f);
  /** \brief Re-walk the orbit of faceDart(f) and assign its darts to f. */
  void assignFace(FaceId f, DartId d);
  /** \brief Flag or unflag f as a boundary (hole) face. */
  void setBoundary(FaceId f, bool boundary);
  /** \brief Renumber live vertices and faces densely; returns the old -> new maps. */
  IndexMaps compact();

  /** \brief Raw arrays, for the validator and its tests only (twin, dart face, face dart): every
    *  algorithm goes through the accessors above. */
  const std::vector<std::uint32_t>& rawTwin() const { return twin_; }
  const std::vector<std::uint32_t>& rawDartFace() const { return dart_face_; }
  const std::vector<std::uint32_t>& rawFaceDart() const { return face_dart_; }
  /** \brief Test-only backdoor to corrupt the twin array (validator negative tests). */
  std::vector<std::uint32_t>& rawTwinForTesting() { return twin_; }
  std::vector<std::uint32_t>& rawDartFaceForTesting() { return dart_face_; }

private:
  template <class T>
  static PropertyArray<T>* addTo(PropertyContainer& c, const std::string& name, const T& default_value)
  {
    PropertyArray<T>* a = c.add<T>(name, default_value);
    if (a == nullptr)
      throwPropertyExists(name);
    return a;
  }
  template <class T>
  static PropertyArray<T>* getOrAdd(PropertyContainer& c, const std::string& name, const T& default_value)
  {
    if (PropertyArray<T>* a = c.get<T>(name))
      return a;
    if (c.find(name) != nullptr)
      throwPropertyType(name);
    return c.add<T>(name, default_value);
  }
  [[noreturn]] static void throwPropertyExists(const std::string& name);
  [[noreturn]] static void throwPropertyType(const std::string& name);
  void touch();

  std::vector<Vec3> position_;
  std::vector<std::uint32_t> twin_;      ///< 3 per vertex slot
  std::vector<std::uint32_t> dart_face_; ///< 3 per vertex slot: face on the left of the dart
  std::vector<std::uint8_t> vertex_alive_;
  std::vector<std::uint32_t> face_dart_; ///< per face slot
  std::vector<std::uint32_t> face_degree_; ///< per face slot, set by assignFace()
  std::vector<std::uint8_t> face_alive_;
  std::vector<std::uint8_t> face_boundary_;
  std::vector<std::uint32_t> free_vertices_;
  std::vector<std::uint32_t> free_faces_;
  std::size_t num_vertices_ = 0;
  std::size_t num_faces_ = 0;
  std::size_t num_boundary_faces_ = 0;
  PropertyContainer vertex_props_;
  PropertyContainer face_props_;
  PropertyContainer dart_props_;
  std::uint64_t revision_ = 0;
};

/** \brief Forward range over live handles (skips tombstones). */
template <class Handle>
class SimplexMesh::Range
{
public:
  class Iterator
  {
  public:
    Iterator(const std::vector<std::uint8_t>* alive, std::uint32_t i) : alive_(alive), i_(i) { skip(); }
    Handle operator*() const { return Handle(i_); }
    Iterator& operator++() { ++i_; skip(); return *this; }
    bool operator!=(const Iterator& o) const { return i_ != o.i_; }
    bool operator==(const Iterator& o) const { return i_ == o.i_; }

  private:
    void skip() { while (i_ < alive_->size() && (*alive_)[i_] == 0) ++i_; }
    const std::vector<std::uint8_t>* alive_;
    std::uint32_t i_;
  };
  explicit Range(const std::vector<std::uint8_t>* alive) : alive_(alive) {}
  Iterator begin() const { return Iterator(alive_, 0); }
  Iterator end() const { return Iterator(alive_, static_cast<std::uint32_t>(alive_->size())); }

private:
  const std::vector<std::uint8_t>* alive_;
};

/** \brief The darts of one face, walked without allocation (SimplexMesh::faceCycle()). */
class SimplexMesh::FaceCycle
{
public:
  class Iterator
  {
  public:
    Iterator(const SimplexMesh* mesh, DartId d, int left) : mesh_(mesh), d_(d), left_(left) {}
    DartId operator*() const { return d_; }
    Iterator& operator++() { d_ = mesh_->faceNext(d_); --left_; return *this; }
    bool operator!=(const Iterator& o) const { return left_ != o.left_; }
    bool operator==(const Iterator& o) const { return left_ == o.left_; }

  private:
    const SimplexMesh* mesh_;
    DartId d_;
    int left_; ///< darts still to visit
  };
  FaceCycle(const SimplexMesh* mesh, FaceId f) : mesh_(mesh), f_(f) {}
  Iterator begin() const { return Iterator(mesh_, mesh_->faceDart(f_), mesh_->faceDegree(f_)); }
  Iterator end() const { return Iterator(mesh_, DartId(), 0); }

private:
  const SimplexMesh* mesh_;
  FaceId f_;
};

inline SimplexMesh::FaceCycle SimplexMesh::faceCycle(FaceId f) const { return FaceCycle(this, f); }
inline SimplexMesh::Range<VertexId> SimplexMesh::vertices() const { return Range<VertexId>(&vertex_alive_); }
inline SimplexMesh::Range<FaceId> SimplexMesh::faces() const { return Range<FaceId>(&face_alive_); }

} // namespace pcl_simplex
