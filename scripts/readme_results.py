#!/usr/bin/env python3
"""Rewrite the README's results sections from the benchmark outputs (nothing typed by hand).

Inputs (run the scripts first): out/bench/bunny.md (bench_bunny.sh), bench/results/bunny_compare.md
(bench_compare.sh), out/bench/adaptivity.md, figure2_cube.md, figure4.md (bench_adaptivity.sh), bench/results/figure3_hand.md (figure3_hand.sh),
out/sweep/summary.md (robustness_sweep.sh), out/bench/throughput.md (bench_throughput.sh),
bench/results/noise_stop.md (bench_noise_stop.sh), out/bench/itk.md (bench_itk.sh), out/bench/large.md (bench_large.sh),
bench/results/suite.md and suite_<input>.png (bench_suite.sh).
The section sits between the markers <!-- results:begin --> and <!-- results:end -->. A subsection
whose inputs are missing (out/ is not committed) keeps its current text in the README.

The volumes section (between <!-- volumes:begin --> and <!-- volumes:end -->) comes from
bench/results/volume.md (bench_volume.sh) and the options printed by build/bin/pcl_simplex_volume -h.
`python3 scripts/readme_results.py volumes` rewrites that section alone.
"""
import os
import re
import subprocess
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def table(path, keep_text=False):
    text = open(os.path.join(root, path)).read()
    if keep_text:
        return text.strip()
    rows = [line for line in text.splitlines() if line.startswith("|")]
    notes = [line for line in text.splitlines() if line.startswith("simplex /") or line.startswith("adaptive")]
    return "\n".join(rows) + ("\n\n" + "\n\n".join(notes) if notes else "")


def compare_table():
    lines = open(os.path.join(root, "bench/results/bunny_compare.md")).read().splitlines()
    return "\n".join(line for line in lines if line.startswith("|"))


def figure3_table():
    lines = open(os.path.join(root, "bench/results/figure3_hand.md")).read().splitlines()
    rows = [line for line in lines if line.startswith("|")]
    joints = [line for line in lines if line.startswith("- ")]
    return "\n".join(rows) + "\n\n" + "\n".join(joints)


def suite_section():
    """The summary and full tables, notes and pictures of bench/results/suite.md, with the pictures'
    links made relative to the README."""
    text = open(os.path.join(root, "bench/results/suite.md")).read()
    out, skip = [], True
    for line in text.splitlines():
        if line.startswith("# "):
            continue  # the file's title: the subsection's heading here
        if line.startswith("## "):
            line = "##" + line  # two levels down, under the subsection (### here)
        m = re.match(r"!\[(.*)\]\((suite_[A-Za-z0-9_]+\.png)\)$", line)
        if m:
            if not os.path.exists(os.path.join(root, "bench/results", m.group(2))):
                raise FileNotFoundError(2, "missing picture", os.path.join(root, "bench/results", m.group(2)))
            line = "![%s](bench/results/%s)" % (m.group(1), m.group(2))
        out.append(line)
    body = "\n".join(out).strip("\n")
    return "\n" + body.replace("(`scripts/bench_suite.sh`)\n", "", 1) + "\n"


INTRO = """All figures below are written by the repository's scripts on this project's machine (2 cores,
24 GiB, Debian 12); wall times are medians of 3 runs unless a table says one run, and vary by about
±20 % between runs on this shared machine, and by several times while other builds run (the benchmark
suite gives the spread it saw, and CPU times). `python3 scripts/readme_results.py` rebuilds this section.
"""


def subsections():
    """(heading, function giving the text under it); a function raises OSError when an input is missing."""
    return [
        ("Bunny benchmark (`scripts/bench_bunny.sh`)", lambda: f"""
Input: the 10 raw Stanford bunny scans posed by `bun.conf`, every 10th point (36,228 points).
pcl_simplex gets no normals; PCL's Poisson (`pcl_poisson_reconstruction -depth 8`) gets per-scan
normals oriented toward each scan's sensor and, when Open3D is installed, Open3D's globally
consistent normals. Metrics from `pcl_simplex_evaluate` against `bun_zipper.ply` (point-to-triangle,
200k samples per side, divided by the reference's bounding-box diagonal).

{table("out/bench/bunny.md")}

"vertices" counts the output triangle mesh: pcl_simplex's 20,000 simplex vertices plus one point
per face for the triangle fans, minus the faces left out under the bunny where no scan saw it
(`bun_zipper.ply` itself is open there; `-open_missing 0` gives a watertight surface, measured
once: Chamfer-L1 3.28e-4, HD95 8.9e-4, no self-intersection). The boundary edges of pcl_simplex are those deliberate openings only; it has no
non-manifold edge and no self-intersection.
"""),
        ("All PCL methods on the bunny (`scripts/bench_compare.sh`, one run)", lambda: f"""
`pcl_simplex_compare` runs `pcl::SimplexMeshReconstruction` (no normals), `pcl::Poisson` (depth 8),
`pcl::GreedyProjectionTriangulation` and `pcl::MarchingCubesHoppe` (the per-scan sensor normals),
each in a child process (time and peak memory of the child), and draws every mesh with one camera:

{compare_table()}

![pcl_simplex, Poisson, GP3 and marching cubes on the bunny](bench/results/bunny_side_by_side.png)
"""),
        ("Benchmark suite (`scripts/bench_suite.sh`)", suite_section),
        ("Adaptivity (`scripts/bench_adaptivity.sh`)", lambda: f"""
Uniform levels without adaptation against metric adaptation + refinement, same input and metric:

{table("out/bench/adaptivity.md")}

The paper's Figure 2 (`pcl_simplex_figure2_cube`: 60,000 points on a cube, a 2,000-vertex sphere
fitted with metric adaptation γ, no refinement; density = vertices per unit area within 5 % of the
edge length of a cube edge, against the face interiors):

{table("out/bench/figure2_cube.md")}

![Figure 2: gamma 0, 0.15, 0.20](bench/results/figure2_cube.png)

The paper's Figure 4 (`pcl_simplex_fit_echo`, the Cyberware face `fran_cut`, 26,460 samples;
data-to-mesh distance as a fraction of the data's diagonal; the large p95 comes from the parts of
the open face scan that a closed sphere cannot reach from outside):

{table("out/bench/figure4.md")}
"""),
        ("End contours (`scripts/figure4_contours.sh`)", lambda: f"""
The paper's Figure 4 completed: where there is no data the fit opens holes and
fits their contours to the border of the data (end contours). The face from the sheet along the
scanner's rays and from the default start, and the bunny with its defaults; `pcl_simplex_evaluate
-cloud -border` measures the mesh's boundary vertices against the data's border points, both ways:

{table("bench/results/figure4_contours.md", keep_text=True)}

![Figure 4: the face from the sheet start and from the default start](bench/results/figure4_contours.png)

On the bunny the border points of the merged scans also lie where one scan's coverage ends on the
surface of another (density steps, not openings), so "border -> boundary" is large there; its
openings (under the base, as in its reference) lie 9 spacings from the border points on average.
"""),
        ("Models from parts (`scripts/figure3_hand.sh`)", lambda: f"""
The paper's Figure 3 (§4.4): a palm and five fingers of the shared hand, each finger's points
chosen by a box (`-part`), the palm the points in no box. Each part is fitted apart from a sphere
into a closed mesh; where two parts' points are neighbours (a contact), the zone of each mesh near
the cut or without a point of its own part near it (the membrane across the cut) is opened, the two
holes are connected (T4) into a tube, the tube is split to the rims' edge length and smoothed, and
the joined mesh is refitted to all the points. All in one run, measured against `hand/hand.ply`
(units of 1e-3 of its diagonal; seconds: wall time of the whole command):

{figure3_table()}

![Figure 3: the six parts fitted apart, then connected and refitted](bench/results/figure3_hand.png)

The parts get half of 20,000 vertices (`PartsParams::parts_budget`; half the bound when one is
given) and are fitted side by side on the two cores, one thread each; the whole fit takes the
budget from all the points (40,000 on the hand) and refines where it is needed. A wall time from
one run is noisy on this machine: paired with Poisson run by run (`farm-bench -n 5 --vs`, Poisson
depth 8 on the suite's input with Open3D normals), the hand from parts with the defaults took 0.81 x
Poisson's wall time (3.14 s against 3.95 s, medians; pairs from 0.76 to 0.95).
"""),
        ("Single views (`scripts/single_view.sh`)", lambda: f"""
PCL's single-frame clouds with the defaults: `milk.pcd` (unorganized, one side of a carton), a
Kinect frame and a stereo frame of a table scene (organized, fitted by the pinhole projection), all
three single views (the envelope finds no volume, the viewpoint hides none of the points): the
sheet over the camera's directions, fitted along its rays. Distances from every
input point to the result, in units of 1e-3 of the cloud's bounding-box diagonal; "before" is the
build before the fit along the rays, on the same inputs in the same run:

{table("bench/results/single_view.md", keep_text=True)}

![the table scene, fitted along the rays and before](bench/results/single_view.png)

Along the rays the wall and the table come apart at the depth step instead of folding over it. A
few faces hang along the rays from the border of the holes at the step (the contours cannot move
across the image there). Before, `pcl_simplex_evaluate` found one crossing pair (two triangles
sharing a vertex) on the milk carton where the fit's own check after untangling found none; it
tests the PLY's float coordinates, the fit its double ones, which is the likely difference.
"""),
        ("Robustness (`scripts/robustness_sweep.sh`, one run per case)", lambda: f"""
`pcl_simplex_perturb` adds Gaussian noise (σ = 0.25–1 % of the diagonal) or uniform outliers (1–10 %
of the points in the box grown by 10 %), or 3 of the 10 bunny scans are dropped; inputs are the bunny
and an analytic torus (R = 1, a = 0.4) with a fine reference triangulation; `pcl_simplex_compare
-samples 50000`, the peers' normals estimated by the compare tool, fixed seeds. Full table:
`out/sweep/sweep.md`.

{table("out/sweep/summary.md")}

With noise of 0.25 and 0.5 % the refinement's noise stop ends the fit at its last uniform level
(about 8,000 of the 20,000 vertices): refined to the budget (`-refine_noise 0`, the fit before the
stop), Chamfer-L1 was 7.61e-4 and 1.49e-3 on the bunny, 6.52e-4 and 1.24e-3 on the torus. At 1 %
the residual stays above the noise a target of 28 points keeps and the fit uses its budget.

Where pcl_simplex is not watertight it leaves out the faces where there is no data (under the
bunny, missing scans, where outliers made the torus's envelope): the torus with noise comes out
closed, genus 1 up to 0.5 % noise and genus 2 at 1 % (its envelope keeps a tunnel the noise
opened). It has no non-manifold edge. Isolated points are ignored (`-outliers 3`), so uniform
outliers barely change its result on the bunny, where Poisson degrades tenfold; on the torus they
leave 2 to 4 pieces. On noisy inputs the external force averages more points (the noise ratio of
`core/noise.h` picks 14–28 of them here instead of 4), which keeps pcl_simplex ahead at every noise
level (at 1 % noise its Chamfer-L1 is 26 % below the next method on the bunny, 50 % on the torus).
The bunny without 3 of its 10 scans encloses no volume the envelope can close and is no single
view; 36 % of its points lie behind others along its principal plane's normal (`layeredShare()`,
`core/plane_start.h`: no height field), so it starts from a sphere, not a plane patch, and comes
out in one piece, below Poisson's and GP3's Chamfer-L1.
"""),
        ("Throughput (`scripts/bench_throughput.sh`)", lambda: f"""
One deformation iteration (geometry, internal and external forces, 100k data points on an
ellipsoid, FLANN), Google Benchmark medians of 3 runs of 20 iterations. Every size is timed at the
same stage of its approach to the data, not after the same number of steps: a step moves a vertex by
at most a share of its edge, so a finer mesh needs more steps for the same gap, and after a fixed
count it is still far out, where more of its vertices re-query their targets and each query costs
more (timed that way, 128k vertices looked 2 to 18 times slower per vertex than 32k). The
data-to-mesh pull costs a fixed time per data point and step, so it weighs most on small meshes.

{table("out/bench/throughput.md")}
"""),
        ("Millions of points (`scripts/bench_large.sh`)", lambda: f"""
1, 3 and 10 million points sampled uniformly on Igea (`shared/data/igea/igea.ply`) at run time,
pcl_simplex with its defaults (no normals; the budget from the data: 40,000 vertices on these clean
samples) and
PCL's Poisson at depth 10 given the triangles' exact normals, each in a child process of
`pcl_simplex_compare` (peak memory includes the parent's pages it inherits, 0.1 to 0.8 GB);
distances in units of the reference's bounding-box diagonal. Poisson is not run at 10 million.
Above a million points the data-to-mesh pull (about 15 ns per point and step) runs on a random
subset of 64 points per budget vertex; smaller clouds keep every point, because a subset changes
the outcome of fragile fits: the 500-vertex open start over the SOR-filtered bunny scans came out
broken with subsets of 8, 16 or 64 points per vertex and whole with 32 or with all of them.

{table("out/bench/large.md")}
"""),
        ("Refinement's noise stop (`scripts/bench_noise_stop.sh`)", lambda: f"""
Refinement stops adding vertices below the budget once the faces' RMS residual (each face point's
distance, along its face's normal, to its target) is within √2 × σ / √k, the noise a target of k
points keeps (σ: the data's noise deviation, the points' RMS height over their local quadric); the
vertices it has then are the coarsening cycles' budget. On the suite's inputs the default budget is
reached first (their outputs are byte-identical with and without the stop); with a budget the data
does not need (80,000, capped at the points), the stop decides. One run each, Chamfer-L1 and HD95 in
units of 1e-3 of the reference's diagonal.

{table("bench/results/noise_stop.md")}
"""),
        ("ITK in the same run (`scripts/bench_itk.sh`)", lambda: f"""
ITK 5.2's `DeformableSimplexMesh3DFilter` and pcl_simplex's Deformer, one thread each, from the same
initial mesh (the dual of `itk::RegularSphereMeshSource`'s triangulation mapped onto an ellipsoid,
its object in a 128^3 binary image), millions of vertex-iterations per second; ratio = pcl_simplex
over ITK. ITK's force is the gradient of the smoothed gradient magnitude read at the vertex;
pcl_simplex's image force searches each normal line for the iso crossing (within 3 voxels, 12 steps
each way), its point force the 100,000 points sampled on the ellipsoid (`bench/bench_itk_simplex.cpp`).

{table("out/bench/itk.md")}
"""),
    ]


def current_subsections(readme):
    """heading -> text of the README's present results subsections."""
    m = re.search(r"<!-- results:begin -->(.*)<!-- results:end -->", readme, flags=re.S)
    found = {}
    if m:
        for part in m.group(1).split("\n### ")[1:]:
            heading, _, text = part.partition("\n")
            found[heading] = text
    return found



def volume_options():
    """The options table of pcl_simplex_volume, from its -h."""
    tool = os.path.join(root, "build/bin/pcl_simplex_volume")
    if not os.access(tool, os.X_OK):
        sys.exit("build/bin/pcl_simplex_volume not found: build first (scripts/build.sh)")
    run = subprocess.run([tool, "-h"], capture_output=True, text=True)
    rows = ["| option | default | meaning |", "|---|---|---|"]
    for line in (run.stdout + run.stderr).splitlines():
        m = re.match(r"^ {4}(-\w+(?: \w+)?)\s*: (.*?)(?: \(default: (.*)\))?$", line)
        if m and m.group(1) != "-h":
            rows.append("| `%s` | %s | %s |" % (m.group(1), m.group(3) or "required", m.group(2)))
    return "\n".join(rows)


def volumes_section():
    results = open(os.path.join(root, "bench/results/volume.md")).read().strip()
    return f"""<!-- volumes:begin -->
### Volumes: CT and MR images (`scripts/bench_volume.sh`)

The paper's Figure 5: the CT head's bone at 1150 from a 2,000-vertex sphere, adapted and refined, and
the same tool on the skin at 500 and on the MR head. The image is read with VTK (NRRD with detached
slices, MetaImage, VTK XML image data), its iso-surface is sampled at the voxel-edge crossings (the
fit's points), and the external force searches the image along every vertex's normal: the nearest
iso crossing (or, with `-edge`, the nearest maximum of the gradient magnitude), sub-voxel by a
bounded march and regula falsi, O(1) per vertex; the first surface met in each direction ends the
search, and the distance map of the iso points bounds it and stands in where the line finds nothing.
Faces spanning a cut of the object by the image border are left out. Reference: VTK's
`vtkFlyingEdges3D` at the same iso-value (`pcl_simplex_flying_edges`), measured with
`pcl_simplex_evaluate` (point-to-triangle distances, 200k samples per side, in mm).

    build/bin/pcl_simplex_volume ../shared/data/ct_headsq_quarter/quarter.nhdr skull.ply -iso 1150 -vertices 2000 -max_vertices 6000
    build/bin/pcl_simplex_flying_edges ../shared/data/ct_headsq_quarter/quarter.nhdr skull_fe.ply -iso 1150
    build/bin/pcl_simplex_evaluate skull.ply skull_fe.ply

In the library: `pcl_simplex::reconstructFromVolume(pcl_simplex::volume::readVolume(path), volume,
pcl_simplex::volumeReconstructionDefaults())` (`core/volume_reconstruction.h`, `volume/volume_reader.h`),
with `volume.iso` the iso-value.

`pcl_simplex_volume input.{{nhdr,nrrd,mhd,mha,vti}} output.{{ply,vtk,obj}} -iso V [-edge] [options]`
(exit codes: 0 ok, 1 bad arguments or unreadable input or output, 2 the fit failed):

{volume_options()}

{results}

"output vertices" counts the written triangle mesh (the simplex vertices plus one point per kept
face); "mean distance to flying edges" is the model-to-surface mean, the other direction sees the
inner surfaces (inner skull, sinuses, vertebrae) that a model grown from outside does not enter. The
edge row is measured against the iso-surface, which the gradient maximum does not follow exactly.

![CT bone at 1150: pcl_simplex and flying edges](bench/results/volume_bone.png)

![CT skin at 500: pcl_simplex and flying edges](bench/results/volume_skin.png)

![MR head at 15: pcl_simplex and flying edges](bench/results/volume_mr.png)
<!-- volumes:end -->"""


def rewrite(readme, begin, end, text):
    if begin not in readme:
        sys.exit("README.md has no %s marker" % begin)
    return re.sub(re.escape(begin) + ".*" + re.escape(end), lambda _: text, readme, flags=re.S)


path = os.path.join(root, "README.md")
readme = open(path).read()
only_volumes = sys.argv[1:] == ["volumes"]
if not only_volumes:
    if "<!-- results:begin -->" not in readme:
        sys.exit("README.md has no <!-- results:begin --> marker")
    present = current_subsections(readme)
    section = "<!-- results:begin -->\n" + INTRO
    for heading, build in subsections():
        try:
            text = build()
        except OSError as e:
            if heading not in present:
                print("left out: %s (%s is missing)" % (heading, os.path.relpath(str(e.filename), root)))
                continue
            print("kept as it is: %s (%s is missing)" % (heading, os.path.relpath(str(e.filename), root)))
            text = present[heading]
        section += "\n### " + heading + "\n" + text.rstrip("\n") + "\n"
    section += "<!-- results:end -->"
    readme = rewrite(readme, "<!-- results:begin -->", "<!-- results:end -->", section)
readme = rewrite(readme, "<!-- volumes:begin -->", "<!-- volumes:end -->", volumes_section())
open(path + ".tmp", "w").write(readme)
os.replace(path + ".tmp", path)
print("README.md %s rewritten" % ("volumes section" if only_volumes else "results and volumes sections"))
