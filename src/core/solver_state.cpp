#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/solver_state.h>

namespace pcl_simplex {

SolverState
SolverState::of(SimplexMesh& mesh)
{
  SolverState s;
  s.velocity = mesh.vertexProperty<Vec3>("v:velocity", Vec3{0.0, 0.0, 0.0});
  s.alpha_weight = mesh.vertexProperty<double>("v:alpha_weight", 1.0);
  s.beta_weight = mesh.vertexProperty<double>("v:beta_weight", 1.0);
  s.reference_eps = mesh.vertexProperty<std::array<double, 3>>("v:reference_eps", {{1.0 / 3, 1.0 / 3, 1.0 / 3}});
  s.reference_phi = mesh.vertexProperty<double>("v:reference_phi", 0.0);
  return s;
}

void
SolverState::reset() const
{
  velocity.resetAll();
  alpha_weight.resetAll();
  beta_weight.resetAll();
  reference_eps.resetAll();
  reference_phi.resetAll();
}

void
captureReferenceShape(SimplexMesh& mesh)
{
  const SolverState s = SolverState::of(mesh);
  SimplexGeometry g;
  computeGeometry(mesh, g);
  for (VertexId v : mesh.vertices()) {
    s.reference_phi[v] = g.phi[v.idx()];
    s.reference_eps[v] = g.eps[v.idx()];
  }
}

} // namespace pcl_simplex
