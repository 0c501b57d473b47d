/**
 * \file solver_state.h
 * \brief The deformation's per-vertex state, as vertex properties of the mesh.
 *
 * | property           | type                 | default           | meaning                                   |
 * |--------------------|----------------------|-------------------|-------------------------------------------|
 * | "v:velocity"       | Vec3                 | (0, 0, 0)         | P(t) - P(t-1): a new vertex starts at rest |
 * | "v:alpha_weight"   | double               | 1                 | multiplies alpha (0 freezes the shape)    |
 * | "v:beta_weight"    | double               | 1                 | multiplies beta (0 ignores the data)      |
 * | "v:reference_eps"  | std::array<double,3> | (1/3, 1/3, 1/3)   | reference metrics eps~ (uniform spacing)  |
 * | "v:reference_phi"  | double               | 0                 | phi0 of ShapeConstraint::ShapeMemory      |
 *
 * Because they are properties, they follow every operator (a split's new vertices get the
 * defaults, compact() moves them, subdivide() gives the children their parent's values).
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <array>

namespace pcl_simplex {

/** \brief Handles to the solver's vertex properties of a mesh (see the file documentation). */
struct SolverState
{
  VertexProperty<Vec3> velocity;
  VertexProperty<double> alpha_weight;
  VertexProperty<double> beta_weight;
  VertexProperty<std::array<double, 3>> reference_eps;
  VertexProperty<double> reference_phi;
  /** \brief The solver properties of mesh, added with their defaults when missing. */
  static SolverState of(SimplexMesh& mesh);
  /** \brief Every vertex at rest (velocity 0); reference metrics and weights are kept. */
  void stop() const { velocity.resetAll(); }
  /** \brief Every property back to its default. */
  void reset() const;
};

/** \brief Memorise the current shape of mesh for ShapeConstraint::ShapeMemory: "v:reference_phi"
  *  and "v:reference_eps" take each vertex's simplex angle and metric parameters, so that the shape
  *  is an equilibrium of the internal force (P = sum eps_j P_j + L(r, d, phi) n). */
void captureReferenceShape(SimplexMesh& mesh);

} // namespace pcl_simplex
