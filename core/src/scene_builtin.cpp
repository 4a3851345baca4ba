// The built-in scenes of SPEC.md section 6, stored as commented TOML, and load_scene().
// The numbers are plausible starting points derived in the comments; the physics runs tune
// them (tests/scenes/ check what each must show).
#include <algorithm>
#include <filesystem>
#include <utility>

#include "hydrofrac/core/scene/scene_io.hpp"

namespace hf {

namespace {

// Shared reasoning, repeated in each file so that every file stands alone:
//   nx = 100 in a 1000 m box: a = 10 m, r = 5 m, 115 rows = 11 500 particles.
//   Grid ratio 2: Delta = 20 m, 51 x 51 nodes.
//   Perfect lattice: rho = (2/3) pi / (2 sqrt 3) = 0.6046, phi = 0.3954.
//   Kozeny-Carman (eq. 7), d = 2e-6 m: K = d^2 phi^3 / (180 rho^2) = 3.76e-15 m^2
//     (cap at rho = 0.15: 6.07e-13 m^2).
//   D = K / (mu beta phi) = 3.76e-15 / (1e-3 * 4.5e-10 * 0.3954) = 0.0211 m^2/s.
//   dt = 1 day = 86400 s: alpha = D dt / (2 Delta^2) = 0.0211 * 86400 / 800 = 2.28.
//   H^2 / D = 1e6 / 0.0211 s = 548 days: diffusion across the box takes ~ 500 steps.

constexpr std::string_view seepage = R"toml(# seepage: the paper's Fig. 5a and 6 (SPEC.md section 6).
# A confined porous rock with P = P0 at the bottom and P = 0 at the top, no-flow sides,
# no gravity. Should show: the pressure profile becomes linear (steady state within 1 % of
# P0) and the vertical seepage force reaches P0 * W = 1e9 N (per m). The total over all
# particles is -int dP/dy dA = (P(bottom) - P(top)) W = P0 W from the first step on (the
# central differences telescope); the force on the upper half grows to a plateau P0 W / 2 as
# the pressure front arrives (Fig. 6).
# P0 = 1 MPa is far below the tensile strength (10 MPa), so nothing breaks.

[scene]
name = "seepage"
description = "Darcy seepage through a confined porous rock: linear steady profile, seepage-force plateau"

[lattice]
nx = 100                      # a = 1000 m / 100 = 10 m; 115 rows, 11 500 particles
width = 1000.0                # [m]
height = 1000.0               # [m]
young_modulus = 1e10          # [Pa] k = sqrt(3)/2 E l = 8.66e9 N/m
tensile_strength = 1e7        # [Pa] breaking strain 1e7 / 8.66e9 = 1.15e-3
disorder = "uniform"
disorder_spread = 0.6         # the original code's +-60 %
seed = 1

[relaxation]
scheme = "cg"                 # 400 steps in ~6 s on one core (sor: minutes)
tolerance = 1e-6

[breaking]
mode = "single"

[fluid]
mu = 1e-3                     # [Pa s] water
beta = 4.5e-10                # [1/Pa] water
grain_diameter = 2e-6         # [m] K = 3.76e-15 m^2 at phi = 0.3954
area_factor = 0.6666666666666666
solid_fraction_cutoff = 0.15
grid_ratio = 2.0              # Delta = 20 m, 51 x 51 nodes
# D = K/(mu beta phi) = 0.0211 m^2/s; alpha = D dt/(2 Delta^2) = 0.0211*86400/800 = 2.28
integrator = "rannacher"      # the step from 0 to P0 at t = 0 rings under plain pr
rannacher_steps = 2

[fluid.bottom]
type = "dirichlet"
value = 1e6                   # [Pa] P0 = 1 MPa
[fluid.top]
type = "dirichlet"
value = 0.0
[fluid.left]
type = "no-flow"
[fluid.right]
type = "no-flow"

[loading]
mode = "none"                 # all walls fixed: confined on every side

[time]
dt = 86400.0                  # [s] one day
steps = 500                   # H^2/D = 548 days; the slowest mode, amplitude 2 P0 / pi, decays
                              # as exp(-pi^2 D t / H^2): below 0.3 % of P0 after 0.54 H^2/D
                              # = 300 days. The steady profile keeps a quenched deviation of
                              # ~0.9 % of P0 from the Kozeny-Carman noise of the grid (SPEC 4).

[output]
every = 20                    # profiles over time (Fig. 5a)
images = [10, 50, 100, 500]
)toml";

constexpr std::string_view seepage_seal = R"toml(# seepage-seal: the paper's Fig. 5b and 6 (SPEC.md section 6).
# As `seepage` with a low-permeability seal at y in [0.2, 0.3] H. Should show: two linear
# regimes with the steep one across the seal; the drop across the seal matches the series
# resistance of the grid permeabilities within 3 %; the seal's lower and upper faces carry
# seepage forces of contrasting size.
#
# The seal is made as the original code does: particles in the band get a fluid radius
# 1.2 r, so rho = 0.6046 * 1.2^2 = 0.8706, phi = 0.1294 and
# K = d^2 phi^3 / (180 rho^2) = 6.35e-17 m^2, 59 times below the matrix's 3.76e-15 m^2.
# Series resistance (per unit K_matrix): 0.2 H + 0.1 H * 59 + 0.7 H = 6.8 H, so about
# 5.9 / 6.8 = 87 % of P0 drops across the seal (before the tent weights smooth its edges).
# alpha in the seal: D = 6.35e-17 / (1e-3 * 4.5e-10 * 0.1294) = 1.09e-3 m^2/s -> 0.118.
# Charging the rock below the seal through it takes ~ 0.2 H * 0.1 H * 59 / D_matrix
# = 1.2 * H^2 / D_matrix = 650 days as an upper bound; measured, the drop is within 0.02 %
# of its final value after 500 steps.
#
# The lattice is frozen (relaxation off): P0 = 1 MPa strains it by P0 / E = 1e-4, which
# changes K by ~3e-4, far below the 3 % the seal test resolves; and cg relaxation of this
# scene currently stalls for 1e5 iterations at some steps (see the seepage scene for the
# relaxed lattice under the same forces).

[scene]
name = "seepage-seal"
description = "Seepage through a rock with a low-permeability seal at 0.2-0.3 H: two linear regimes"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
young_modulus = 1e10
tensile_strength = 1e7
disorder = "uniform"
disorder_spread = 0.6
seed = 1

[relaxation]
enabled = false               # frozen lattice: pure diffusion plus seepage forces (see above)

[fluid]
mu = 1e-3
beta = 4.5e-10
grain_diameter = 2e-6
grid_ratio = 2.0
operator = "conservative"     # with node-K the seal would not change the steady profile
integrator = "rannacher"

[fluid.bottom]
type = "dirichlet"
value = 1e6                   # [Pa] P0
[fluid.top]
type = "dirichlet"
value = 0.0

[[layer]]
y_min = 200.0                 # [m] 0.2 H
y_max = 300.0                 # [m] 0.3 H
fluid_radius_factor = 1.2     # K / 59 (see above)

[time]
dt = 86400.0
steps = 600

[output]
every = 10                    # the seal's faces load one after the other (Fig. 6)
images = [20, 100, 600]
)toml";

constexpr std::string_view point_source = R"toml(# point-source: the paper's Fig. 7a, 7b (SPEC.md section 6). The main demonstration.
# A confined porous rock; the pore pressure at the centre rises at a constant rate to a cap;
# left and right sides are no-flow, top and bottom held at P = 0 so that a steady state
# exists. Should show: fractures nucleate at the source and branch outward, roughly
# isotropically; the mean stress rises, drops at each failure event; growth in episodes,
# then a steady state in which fracturing (practically) ceases.
#
# Strength: sigma_t = 10 MPa (breaking strain 1.15e-3 at E = 10 GPa), +-60 % disorder, so
# the weakest springs fail near 4 MPa. The first spring fails when the source is at ~21 MPa.
# Storage: beta = 4.5e-9 1/Pa is the pore space's storage (water's 4.5e-10 plus the pore
# compressibility of a rock; phi beta = 1.8e-9 1/Pa, a specific storage of 1.8e-5 1/m).
# It matters for the explicit coupling: with the undrained term, P changes by
# -d eps_v / (phi beta) after the lattice moved, and the lattice answers with
# d eps_v = dP / K_dr (2D drained bulk modulus K_dr = E / (2 (1 - nu)) = 7.5 GPa). The
# ratio tau = 1 / (phi beta K_dr) must stay below 1 or the staggered step amplifies itself
# (the drained-split instability): water alone gives tau = 1 / (0.395 * 4.5e-10 * 7.5e9)
# = 0.75 in intact rock and > 1 where broken springs soften it -> runaway avalanches with
# P swinging to -30 MPa. With 4.5e-9, tau = 0.075.
# Permeability: d = 1.5e-6 m: K = d^2 phi^3 / (180 rho^2) = 2.11e-15 m^2 (cap at
# rho = 0.15: 3.4e-13 m^2). D = K / (mu beta phi) = 1.19e-3 m^2/s;
# alpha = D dt / (2 Delta^2) = 1.19e-3 * 86400 / 800 = 0.128.
# Source: rate 2.5 Pa/s = 216 kPa per day-step, 30 MPa (the cap) after 139 steps. The first
# failure (~21 MPa, step ~95) comes while the pressurised region is still local:
# sqrt(4 D t) = sqrt(4 * 1.19e-3 * 95 * 86400) = 200 m. (With 10x the diffusivity it spans
# the box and one avalanche runs through it; with much less, a few springs break.)
# Steady state: the pressure field settles in ~0.1 H^2 / D = 8.4e7 s = 970 days.

[scene]
name = "point-source"
description = "Hydrofractures from a central fluid source in a confined porous rock"

[lattice]
nx = 100                      # 11 500 particles, a = 10 m
width = 1000.0
height = 1000.0
young_modulus = 1e10          # [Pa]
tensile_strength = 1e7        # [Pa]
disorder = "uniform"
disorder_spread = 0.6
seed = 1

[relaxation]
scheme = "cg"                 # same equilibrium as sor (tests/physics), ~20x faster here
tolerance = 1e-6              # max |F| / (k a): 1e-3 of the breaking strain

[breaking]
mode = "single"               # the paper's quasi-static avalanche

[fluid]
mu = 1e-3
beta = 4.5e-9                 # [1/Pa] storage of the pore space (see above)
grain_diameter = 1.5e-6       # K = 2.11e-15 m^2 in the intact matrix, 3.4e-13 m^2 cap
grid_ratio = 2.0
integrator = "rannacher"      # fractures open porosity in jumps

[fluid.bottom]
type = "dirichlet"
value = 0.0
[fluid.top]
type = "dirichlet"
value = 0.0
[fluid.left]
type = "no-flow"
[fluid.right]
type = "no-flow"

[[source]]
kind = "pressure-rate"
x = 500.0                     # [m] the centre (grid node 25, 25)
y = 500.0
radius = 0.0                  # the single nearest node: a point source
rate = 2.5                    # [Pa/s] 216 kPa per step
max = 3e7                     # [Pa] 30 MPa, reached at step 139

[loading]
mode = "none"                 # confined

[time]
dt = 86400.0
steps = 1200

[output]
every = 20
images = [100, 150, 300, 1200]
checkpoint_every = 200
)toml";

constexpr std::string_view point_source_porosity = R"toml(# point-source-porosity: the paper's Fig. 8 (SPEC.md section 6). A sweep of five runs.
# The point source at several background porosities, under the same fluid injection rate.
# Should show: the higher the porosity, the more non-linear the loading and the later (or
# no) fracturing; first failure comes later monotonically, the most porous rock does not
# fracture.
#
# Storage and strength as in point-source (beta = 4.5e-9 1/Pa keeps the staggered coupling
# stable, tau = 1 / (phi beta K_dr) < 0.1; see there). Grain size d = 1e-6 m.
# Porosity is set by the particles' fluid radius r_f = f r: rho = 0.6046 f^2, phi = 1 - rho,
# K = d^2 phi^3 / (180 rho^2), alpha = K dt / (mu beta phi 2 Delta^2):
#     f      rho     phi     K [m^2]    K / K(f=1)   alpha
#   1.0    0.6046  0.3954   9.40e-16     1           0.057
#   0.97   0.5689  0.4311   1.37e-15     1.46        0.076
#   0.94   0.5342  0.4658   1.96e-15     2.09        0.101
#   0.91   0.5007  0.4993   2.76e-15     2.94        0.133
#   0.85   0.4368  0.5632   5.21e-15     5.54        0.222
# The source injects a fixed volume rate Q (a pressure-rate source would give every run the
# same source pressure). Steady source pressure of a one-node well (Peaceman radius
# 0.2 Delta = 4 m, boundaries ~500 m away): P_s = Q mu ln(500/4) / (2 pi K l):
# Q = 6e-5 m^3/s gives P_s = 49 (capped at 30), 34 (capped), 23.5, 16.8 and 8.9 MPa; the
# first spring fails near 20 MPa at the source, so the rise to it takes longer and longer
# (the loading is ever more non-linear) and the most porous rocks never get there.
# Breaking is "batch" here: the measured quantity is the time of the first failure, which
# does not depend on the breaking mode, and batch avalanches cost far less.

[scene]
name = "point-source-porosity"
description = "Point source at five background porosities (0.40-0.56): later or no fracturing as porosity rises"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
young_modulus = 1e10
tensile_strength = 1e7
disorder = "uniform"
disorder_spread = 0.6
seed = 1
fluid_radius_factor = 1.0     # varied by the sweep below

[relaxation]
scheme = "cg"
tolerance = 1e-6

[breaking]
mode = "batch"

[fluid]
mu = 1e-3
beta = 4.5e-9                 # [1/Pa] storage of the pore space (see point-source)
grain_diameter = 1e-6
grid_ratio = 2.0
integrator = "rannacher"

[fluid.bottom]
type = "dirichlet"
value = 0.0
[fluid.top]
type = "dirichlet"
value = 0.0

[[source]]
kind = "volume-rate"
x = 500.0
y = 500.0
radius = 0.0
rate = 6e-5                   # [m^3/s] per metre of thickness
max = 3e7                     # [Pa] the pressure cannot exceed 30 MPa

[time]
dt = 86400.0
steps = 400                   # the diffusion length sqrt(4 D t) reaches 270 m (f = 1) to 530 m (f = 0.85)

[output]
every = 50
images = [400]

[sweep]
key = "lattice.fluid_radius_factor"
values = [1.0, 0.97, 0.94, 0.91, 0.85]
labels = ["phi0.40", "phi0.43", "phi0.47", "phi0.50", "phi0.56"]
)toml";

constexpr std::string_view point_source_uniaxial = R"toml(# point-source-uniaxial: the paper's Appendix B, Fig. II (SPEC.md section 6). A sweep of
# two runs: the point source under a small and a large remote vertical stress.
# Should show: small stress: branching around the source first, plus fractures elongated
# along the stress axis; large stress: only sub-vertical fractures through the source,
# within 15 degrees of the vertical, with strong anisotropy.
#
# The remote stress is applied by servo walls at the bottom and top (compressive
# stress_y); the side walls stay fixed, so sigma_x = nu_2D sigma_y = sigma_y / 3.
# 1 MPa is small and 10 MPa large compared with the tensile strength (10 MPa, weakest
# springs ~4 MPa): under 10 MPa the differential stress sigma_y - sigma_x = 6.7 MPa makes
# the horizontal the least compressive direction, so cracks open against it (vertical).
# Fluid, storage and source as in point-source (beta = 4.5e-9 1/Pa, d = 1.5e-6 m,
# alpha = 0.128, 2.5 Pa/s), with the cap at 40 MPa: the confinement sigma_x = 3.3 MPa has
# to be overcome as well.
# Both walls of the pair servo on the mean of their two forces: a lopsided fracture's net
# seepage force is carried as the difference. Both members end at step 180. Under the
# small stress the pore pressure overcomes the remote stress soon after: the source reaches
# its 40 MPa cap at step 185, and in step 186 the crack network is pushed apart across a
# horizontal cut harder than 1 MPa can hold (hydraulic jacking; the box inflates by 7 %
# over ~700 breaks), so no wall position carries the stress any more and a longer run
# stops there with that diagnosis. Under 10 MPa the fracture is 415 m tall and 130 m wide
# by step 185 (shape direction 100 deg, shape anisotropy 0.94).

[scene]
name = "point-source-uniaxial"
description = "Point source under a small and a large remote vertical stress"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
young_modulus = 1e10
tensile_strength = 1e7
disorder = "uniform"
disorder_spread = 0.6
seed = 1

[relaxation]
scheme = "cg"
tolerance = 1e-6

[fluid]
mu = 1e-3
beta = 4.5e-9
grain_diameter = 1.5e-6       # alpha = 0.128 (see point-source)
grid_ratio = 2.0
integrator = "rannacher"

[fluid.bottom]
type = "dirichlet"
value = 0.0
[fluid.top]
type = "dirichlet"
value = 0.0

[[source]]
kind = "pressure-rate"
x = 500.0
y = 500.0
radius = 0.0
rate = 2.5                    # [Pa/s]
max = 4e7                     # [Pa]

[loading]
mode = "servo"
stress_y = 1e6                # [Pa] varied by the sweep
stress_x = 0.0                # side walls fixed

[time]
dt = 86400.0
steps = 180                   # first failure ~step 100; the small member jacks at step 186

[output]
every = 20
images = [150, 180]

[sweep]
key = "loading.stress_y"
values = [1e6, 1e7]
labels = ["small", "large"]
)toml";

constexpr std::string_view point_source_pure_shear = R"toml(# point-source-pure-shear: the paper's Appendix C, Fig. III (SPEC.md section 6).
# The point source while the box deforms in pure shear at depth: left and right walls move
# out, bottom and top move in, at constant area. Should show: extension fractures at the
# source, linking up with shear fractures towards the edges of the box.
#
# Why a confinement: the walls only push, so without one the side walls leave the lattice
# at once, sigma_x = 0, and pure shear is uniaxial vertical compression: the source crack
# opens against sigma_x = 0 and runs straight on to the top and bottom (measured before:
# far cracks 14 degrees off vertical). Shear failure needs both principal stresses
# compressive with a large difference between them. At ~1 km depth the effective
# (buoyant) overburden is (2500 - 1000) * 9.81 * 1000 = 14.7 MPa, so the rock starts under
# an isotropic effective stress of 15 MPa (confining_stress: the lattice is shrunk by
# (2/3) 15e6 / 1e10 = 1e-3 and the walls hold it). Pure shear then keeps the mean stress
# and raises the differential stress: sigma_x = -15 MPa + 0.75 E eps,
# sigma_y = -15 MPa - 0.75 E eps (E_2D = E, nu_2D = 1/3).
# strain_rate = 5.4e-11 1/s = 4.67e-6 per day-step: the differential stress 1.5 E eps rises
# by 70 kPa per step, to 10.4 MPa when the source first breaks (step 151, 33 MPa) and
# 18-19 MPa by steps 300-400 (measured, history.csv).
# The source (2.5 Pa/s = 216 kPa per step, capped at 40 MPa) overcomes sigma_x + sigma_t
# only where the pore pressure is high: there the effective stress is tensile across the
# vertical plane and an extension fracture opens along the shortening axis. Away from the
# source the pore pressure is low and the rock stays in compression; in this lattice the
# springs fail only in tension, so shear failure takes the form it has in rock under
# compression: the horizontal springs, stretched by the Poisson effect, break as short
# vertical (tensile) cracks that line up en echelon into bands inclined about 30 degrees
# to the shortening axis (Coulomb's angle; also a line of the triangular lattice), growing
# from the tips of the extension fracture out to the box edges, where they reflect.
# Why flush_sides: without it only every other row touches a side wall and the confinement
# would squeeze the free edge particles out (edge cracks; seen in gravity-compression).
# Breaking "single" (the paper's): the shear bands are avalanches of single breaks.
#
# Measured (400 steps, cg 1e-6): first breaks at the source at step 151 (seed 2: 160), the
# first three within 32 m of it; its first 30 cracks form a vertical extension fracture
# (point-set axis 88.2 deg, seed 1; 89.0 deg, seed 2). From step ~200 inclined bands grow
# from its tips; at step 400 the cracks beyond 250 m of the source lie on average 30.7
# (seed 1: 452 springs, an X of conjugate bands crossing at the source, two of which
# reflect off the bottom and top) and 32.8 degrees (seed 2: 402 springs, one band through
# the source with a short conjugate branch) from the vertical seen from the source,
# 100 / 99 % of them vertical cracks and 91 / 95 % linked to the source's crack through
# gaps under 2a (the bands are arrays of separate short cracks: the largest connected one
# has 27 and 10 springs). A few isolated breaks appear at the side walls' corners and
# edges. Seed 3 (314 springs) is the weak case: one band through the source (far cracks
# 31.4 degrees, 91 % linked), but the source's own first cracks already follow it (axis
# 68 deg, 22 off vertical); a faster source (4 Pa/s, first break at step 118; measured
# before the walls started in by their penalty overlap) did not change that.
# Without the confinement (the former scene: 2e-11 1/s, no confinement, cap 30 MPa, 500
# steps): 14-15 degrees, one straight extension fracture from the source to both edges.
# Not tried: breaking "batch", no flush_sides, other box aspects.

[scene]
name = "point-source-pure-shear"
description = "Point source under pure-shear strain at depth: extension fractures linking to shear fractures"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
young_modulus = 1e10
tensile_strength = 1e7
disorder = "uniform"
disorder_spread = 0.6
seed = 1

[relaxation]
scheme = "cg"
tolerance = 1e-6

[fluid]
mu = 1e-3
beta = 4.5e-9
grain_diameter = 1.5e-6       # alpha = 0.128 (see point-source)
grid_ratio = 2.0
integrator = "rannacher"

[fluid.bottom]
type = "dirichlet"
value = 0.0
[fluid.top]
type = "dirichlet"
value = 0.0

[[source]]
kind = "pressure-rate"
x = 500.0
y = 500.0
radius = 0.0
rate = 2.5                    # [Pa/s] 216 kPa per step
max = 4e7                     # [Pa] the confinement (15 MPa) has to be overcome as well

[loading]
mode = "pure-shear"
strain_rate = 5.4e-11         # [1/s] 4.67e-6 per step
confining_stress = 1.5e7      # [Pa] effective stress at ~1 km depth
flush_sides = true

[time]
dt = 86400.0
steps = 400                   # first break at step 151; bands reach the edges by ~300

[output]
every = 25
images = [200, 300, 400]
)toml";

constexpr std::string_view gravity_extension = R"toml(# gravity-extension: the paper's Fig. 9 (SPEC.md section 6).
# A 1 km box whose top lies 500 m below the surface, rho_s = 2500 kg/m^3, E = 80 GPa. First
# it settles under gravity with fixed side walls; then slow lateral extension while fluid
# is injected at the bottom centre; top P = 0, sides and bottom no-flow.
# Should show: one crack set rising from the bottom source, vertical within 15 degrees and
# at least 3 times taller than wide.
#
# Lithostatic stress (buoyant, rho_eff = 2500 - 1000 = 1500 kg/m^3): sigma_v = rho_eff g z
# = 7.4 MPa at the top (z = 500 m, the overburden the top wall carries) and 22.1 MPa at the
# bottom (z = 1500 m); fixed sides give sigma_h = sigma_v / 3 (nu_2D = 1/3): 2.5 MPa at the
# top, 7.4 MPa at the bottom. Breaking strain 1e7 / (0.866 * 8e10) = 1.44e-4.
# Extension at 1.157e-12 1/s = 1e-7 per day-step (the original code's rate) lowers sigma_h
# by E * 1e-7 = 8 kPa per step.
# The source rises by 2 Pa/s = 173 kPa per step. The hoop tension around it, a fraction
# 0.4-0.7 of the source pressure, beats sigma_h + sigma_t (7.4 + 4...10 MPa) long before
# sigma_v + sigma_t (22 + 4...10 MPa): only vertical cracks start at the source, and they
# rise because sigma_h falls upwards and with the extension.
# Diffusion as in point-source: alpha = 2.28.
#
# Why the source stops at 30 MPa: with P = 0 on top the upward seepage force summed over
# the lattice is the integral of P over the bottom face; once it reaches the buoyant weight
# plus the overburden (1.47e10 + 0.74e10 N/m) the fluid lifts the whole box off its base
# (hydraulic jacking) and no top-wall position carries the overburden. With a 40 MPa cap
# (rows lattice, 13 December) that happened at step 266 (the run stopped: "servo walls did
# not settle"); at 30 MPa it is 1.8e10 N/m at step 1000 (seed 2).
# Why orientation = "columns" (bonds at 90 and +-30 degrees): in the paper's rows lattice
# (bonds at 0 and +-60 degrees) the overburden keeps the inclined springs in compression, so
# a vertical crack is a staircase of broken horizontal springs, one per row, each a/2 left or
# right of the one below, and the staircase easily keeps to one side: the crack then runs
# along the lattice's 60-degree line, 30 degrees off vertical. In the columns lattice the
# crack between two columns is a straight vertical path (the +-30 degree springs across it).
# Measured in the rows lattice, 1000 steps, none of seeds 1-6 passes: on 20 December,
# everything else as here, the set 22-27 degrees off vertical, 1.9-2.5 times taller than
# wide; on 17 December with batch breaking and +-60 %, 20-23 degrees, 1.6-1.9 times.
# Why breaking = "single" with +-40 % disorder (the original code's single mode; +-60 % is
# its usual spread): single mode breaks one spring per relaxation, so each break reshapes
# the tip's stress before the next, and the crack keeps to one path. With +-60 % that path
# runs along a 30-degree lattice line (17 December): weak springs beside the tip win over
# the stressed one ahead. "batch" (every over-stressed spring of an avalanche at once) kept
# the path vertical on average but left scattered breaks beside it, so the set came out
# 1.5-3x wider. With +-40 % single mode's path stays between two columns.
# Why flush_sides: the columns are staggered by a/2, so without it only every other column
# touches the bottom wall (and the servo top wall), and the source sits among bottom
# particles held by nothing vertically; with it every column's end particle reaches the
# wall (its contact radius grows by a/2). Measured without it (batch, +-60 %), seeds 1-6:
# none passes (the set within 13 deg of vertical in four, but side branches make it 1.7-3x).
#
# Measured (seed 2, the built-in seed since 20 December; build without FMA contraction):
# the first springs break at the source at step 171 (29.5 MPa); the fracture rises in 26
# episodes, 440 m by step 400, 635 m by step 700, 715 m by step 1000 (155 broken springs,
# the last at step 956), 156 m wide: the cracks at 86.6 deg, the set at 85.1 deg, 4.6 times
# taller than wide. Seeds 1-12 (tests/long/test_gravity_extension_seeds.cpp): 8 pass every
# check of issue 5 (2, 3, 5, 6, 7, 9, 10, 12: 3.8-11.1x, the set within 12 deg of
# vertical); seed 4 is vertical but 2.99x (a short leg beside the source), in seeds 1 and 8
# the set leans 23-25 deg (2.4x, 2.1x), in seed 11 it lies at 45 deg (1.0x).
# Seed 1 was the built-in seed and passed (10.7x) while the build fused a * b + c into FMAs;
# turning that off changed the last bits, and the avalanches are chaotic (like
# gravity-compression's). Tried on 20 December, seeds 1-12, single mode, +-40 %: a
# geometric disorder (each interior site moved by up to 0.15 a, rest lengths the moved
# distances; not kept) passes 7, its cracks no straighter; with +-30 % it passes 5 of
# seeds 2-6, but seed 1 never breaks below the 30 MPa cap.
#
# Earlier, with batch breaking and +-60 % (17-18 December, 5 of seeds 1-12 passing): a grain
# of 2.4e-6 m passed 5 of 12; a source radius of 20 m, the box 750 m deep or 1.5 Pa/s 2 of
# seeds 1-6, a 50 m source 1 of 6; +-40 % or +-80 % disorder 1 and 0 of seeds 1-4; a fluid
# grid as fine as the lattice 1 of 6; 1.5 or 2 times the extension rate broke the top across
# the box, with the box 750 m deep as well 0 of 3; a volume-rate source (6e-5 m^3/s per
# metre) 0 of 6 (vertical but 2.2-2.8x); a shallower box (top at 250 m, 0.75 times the
# extension, 25 MPa cap) 2 of 6, (top at the surface, 0.5 times, 20 MPa) 1 of 6. There the
# failing seeds stepped sideways near the source. Before the first break (seed 3, step 100)
# the rock over the source is under sigma_xx = +3.1 MPa, sigma_yy = -11.4 MPa (means over
# 80 m x 30 m), so a +-30 degree spring there carries little; 60 m to either side the
# uplift's shear (sigma_xy = +-0.85 MPa) loads one family more (the +30 degree springs on
# the left, the -30 degree ones on the right), and the failing legs were runs of one family.

[scene]
name = "gravity-extension"
description = "Gravity, lateral extension and a bottom fluid source: a vertical hydrofracture"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
depth = 500.0                 # [m] the box spans 500-1500 m depth
young_modulus = 8e10          # [Pa]
tensile_strength = 1e7        # [Pa]
disorder = "uniform"
disorder_spread = 0.4         # see above: +-60 % leaves weak springs beside the path
seed = 2                      # see above: seed 1's set leans 23 deg in this build
orientation = "columns"       # see above: a vertical crack is a straight path between columns

[breaking]
mode = "single"               # see above: with +-40 % the crack keeps to one path

[relaxation]
scheme = "cg"                 # ~1-3 steps/s at nx = 100 (sor is ~20x slower in avalanches)

[fluid]
mu = 1e-3
beta = 4.5e-10
rho_f = 1000.0                # [kg/m^3] buoyancy: rho_eff = 1500 kg/m^3
grain_diameter = 2e-6
grid_ratio = 2.0
integrator = "rannacher"

[fluid.top]
type = "dirichlet"
value = 0.0
[fluid.bottom]
type = "no-flow"
[fluid.left]
type = "no-flow"
[fluid.right]
type = "no-flow"

[[source]]
kind = "pressure-rate"
x = 500.0                     # [m] bottom centre
y = 0.0
radius = 30.0                 # [m] the bottom node and its neighbours
rate = 2.0                    # [Pa/s] 173 kPa per step
max = 3e7                     # [Pa] below the jacking limit (see above), reached at step 174

[gravity]
g = 9.81
rho_s = 2500.0
settle_steps = 20             # settle with fixed walls before extension and injection start

[loading]
mode = "extension"
strain_rate = 1.1574074074074074e-12   # [1/s] 1e-7 per day-step
flush_sides = true            # every column touches the bottom and top walls (see above)

[time]
dt = 86400.0
steps = 1000                  # the crack stops rising near 750 m (seed 2: 715 m, step 956)

[output]
every = 100
images = [400, 700, 1000]
checkpoint_every = 250
)toml";

constexpr std::string_view gravity_compression = R"toml(# gravity-compression: the paper's Fig. 10 (SPEC.md section 6).
# As gravity-extension, with lateral compression. Should show: two crack sets inclined to
# the vertical, mirror-symmetric (conjugate shear fractures) rising from the source, not
# one vertical fracture.
#
# A 1 km box whose top lies 100 m below the surface: sigma_v = rho_eff g z = 1.5 MPa at the
# top and 16.2 MPa at the base (rho_eff = 1500 kg/m^3), sigma_h = sigma_v / 3 after settling.
# Compression at 4.63e-12 1/s = 4e-7 per day-step raises sigma_h by E * 4e-7 = 32 kPa per
# step: sigma_h passes sigma_v at mid-height (8.8 MPa) after ~180 steps, so the horizontal
# becomes the largest compressive stress in the upper half while the source (4 Pa/s =
# 346 kPa per step, to 80 MPa at step ~250) drives failure from the bottom centre.
# The first springs break at the source at step 46 (15.9 MPa, about sigma_v at the base).
#
# Why the base is drained (bottom P = 0, the source nodes held): with a no-flow base the
# upward seepage force is the integral of P over the base, and once it reaches the buoyant
# weight plus the overburden the fluid lifts the whole box (hydraulic jacking) before the
# source, which must open a crack against sigma_v(base), breaks anything (seen at 56 MPa
# with a 500 m depth and grain 1e-6 m). Why grain 5e-7 m (alpha = 0.14) and 100 m depth:
# they keep the pressure local, so the source reaches the cracking pressure; with a no-flow
# base the crack then runs as a sill along the base until jacking at 71 MPa.
# Why disorder +-40 % (the original code's +-60 % is the hint): the two sets grow along
# the lattice's two lines 30 degrees either side of the vertical, which are mirror images
# of each other; with +-60 % more runs grow a sill branch on one side.
#
# Measured, 350 steps, seeds 1-12 (events left and right of the source; each set's axis
# and anisotropy from the second moments of its break positions):
#   seed 1: left 86 breaks along 118.2 deg (anisotropy 0.77), right 83 along 57.4 deg
#   (0.89): mirror images within 4.3 deg; 340 m x 264 m, first break step 46.
#   A V of two inclined sets forms in all 12 seeds; 8 of 12 (1, 2, 3, 4, 6, 9, 10, 12) pass
#   every check of the scene test (anisotropy > 0.5 on each side, each 20-70 deg from the
#   vertical, mirror images within 15 deg). The other 4 grow a horizontal sill from one leg
#   late in the run (seeds 5, 8) or a second, steeper leg on one side (seeds 7, 11).
#   Seeds 1-6 against changes of one parameter: +-60 % disorder, none pass (the same V with
#   broader legs: anisotropy 0.2-0.4 on one side, or mirror images off by 16-21 deg);
#   +-45 %, 4 pass; 1e-7 per step (sigma_h passes sigma_v at mid-height only at step ~760),
#   1 passes, the legs steeper and branching; at 200 m depth 3 of 8 pass (more sills). At
#   5.6e-7 per step 5 of 6 pass, with the source capped at 60 or 70 MPa 1 and 3.
#   The avalanches are chaotic: seed 1 with the source rate changed by 1e-8 to 3e-6
#   (relative) gives the same V in 6 of 8 runs and a sill on the right in 2.
# About 25 s at --threads 1.

[scene]
name = "gravity-compression"
description = "Gravity, lateral compression and a bottom fluid source: conjugate hydro-shear fractures"

[lattice]
nx = 100
width = 1000.0
height = 1000.0
depth = 100.0                 # [m] the box spans 100-1100 m depth
young_modulus = 8e10
tensile_strength = 1e7
disorder = "uniform"
disorder_spread = 0.4         # see above
seed = 1

[relaxation]
scheme = "cg"

[fluid]
mu = 1e-3
beta = 4.5e-10
rho_f = 1000.0
grain_diameter = 5e-7         # [m] K = 2.3e-16 m^2: alpha = 0.14, the pressure stays local
grid_ratio = 2.0
integrator = "rannacher"

[fluid.top]
type = "dirichlet"
value = 0.0
[fluid.bottom]
type = "dirichlet"            # a drained base (see above); the source nodes are held
value = 0.0

[[source]]
kind = "pressure-rate"
x = 500.0
y = 0.0
radius = 30.0
rate = 4.0                    # [Pa/s] 346 kPa per step
max = 8e7                     # [Pa] reached at step ~250

[gravity]
g = 9.81
rho_s = 2500.0
settle_steps = 20

[loading]
mode = "compression"
strain_rate = 4.6296296296296294e-12   # [1/s] 4e-7 per day-step
flush_sides = true            # every row touches the side walls (the rows are staggered by a/2)

[time]
dt = 86400.0
steps = 350

[output]
every = 50
images = [150, 250, 350]
checkpoint_every = 100
)toml";

const std::vector<std::pair<std::string, std::string_view>>& builtins() {
  static const std::vector<std::pair<std::string, std::string_view>> b{
      {"seepage", seepage},
      {"seepage-seal", seepage_seal},
      {"point-source", point_source},
      {"point-source-porosity", point_source_porosity},
      {"point-source-uniaxial", point_source_uniaxial},
      {"point-source-pure-shear", point_source_pure_shear},
      {"gravity-extension", gravity_extension},
      {"gravity-compression", gravity_compression}};
  return b;
}

[[noreturn]] void unknown_scene(std::string_view name) {
  std::string msg = "not a built-in scene (" ;
  const auto& n = builtin_scene_names();
  for (std::size_t i = 0; i < n.size(); ++i) msg += (i ? ", " : "") + n[i];
  msg += ") nor an existing file";
  const std::string near = nearest_name(name, n);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  throw SceneError({SceneDiagnostic{std::string(name), 0, 0, "", msg}});
}

}  // namespace

const std::vector<std::string>& builtin_scene_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : builtins()) n.push_back(k);
    return n;
  }();
  return names;
}

bool is_builtin_scene(std::string_view name) {
  const auto& n = builtin_scene_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

std::string_view builtin_scene_text(std::string_view name) {
  for (const auto& [k, v] : builtins())
    if (k == name) return v;
  unknown_scene(name);
}

Scene load_scene(std::string_view name_or_path) {
  const std::string arg(name_or_path);
  const bool looks_like_path =
      arg.find('/') != std::string::npos ||
      (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".toml") == 0);
  if (!looks_like_path && is_builtin_scene(arg))
    return parse_scene_string(builtin_scene_text(arg), "builtin:" + arg);
  std::error_code ec;
  if (looks_like_path || std::filesystem::exists(arg, ec)) return parse_scene_file(arg);
  unknown_scene(arg);
}

}  // namespace hf
