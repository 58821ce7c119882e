"""The 2-D dam break of PySPH 1.0b2's weakly compressible scheme, as `cargo xtask bench --peers` times it
beside sph: a 1 x 2 m water column in the corner of a 4 x 4 m tank with four layers of wall particles,
dx = 0.01 (20,301 fluid particles), h = 1.3 dx evolved with the density, Tait's equation with gamma = 7
and c0 = 10 sqrt(2 g H), Monaghan's alpha = 0.1, the Wendland quintic kernel, the PEC integrator with
adaptive steps at CFL 0.3. (PySPH's own example of this case reads h and the masses from its default
spacing whatever `--dx` says, so it is set up here.)

Run with PySPH's own options, e.g. `--tf 0.14 --disable-output`. Prints one JSON line: the solve's wall
time in seconds, the steps, the fluid particles and the front (the largest x of the fluid).
"""
import json
import time

import numpy as np
from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.integrator import PECIntegrator
from pysph.sph.scheme import WCSPHScheme
from pysph.tools.geometry import get_2d_block, get_2d_tank

DX = 0.01
HDX = 1.3
RHO0 = 1000.0
GRAVITY = 9.81
COLUMN = (1.0, 2.0)
C0 = 10.0 * np.sqrt(2.0 * GRAVITY * COLUMN[1])


class PeerDamBreak(Application):
    def create_scheme(self):
        return WCSPHScheme(
            ["fluid"], ["boundary"], dim=2, rho0=RHO0, c0=C0, h0=HDX * DX,
            hdx=HDX, gy=-GRAVITY, alpha=0.1, beta=0.0, gamma=7.0,
            hg_correction=True, update_h=True,
        )

    def configure_scheme(self):
        h = HDX * DX
        self.scheme.configure_solver(
            kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator,
            dt=0.125 * h / C0, adaptive_timestep=True, cfl=0.3, n_damp=50,
            fixed_h=False, tf=0.14,
        )

    def create_particles(self):
        h, m = HDX * DX, DX * DX * RHO0
        xw, yw = get_2d_tank(dx=DX, length=4.0, height=4.0, base_center=[2, 0],
                             num_layers=4)
        xf, yf = get_2d_block(dx=DX, length=COLUMN[0], height=COLUMN[1],
                              center=[0.5 * COLUMN[0], 0.5 * COLUMN[1]])
        fluid = get_particle_array(name="fluid", x=xf + DX, y=yf + DX, h=h, m=m,
                                   rho=RHO0)
        wall = get_particle_array(name="boundary", x=xw, y=yw, h=h, m=m, rho=RHO0)
        self.scheme.setup_properties([fluid, wall])
        return [fluid, wall]


if __name__ == "__main__":
    app = PeerDamBreak()
    # (parses the command line, builds and compiles the equations)
    app.setup()
    start = time.perf_counter()
    app.solver.solve(False)
    wall = time.perf_counter() - start
    fluid = app.particles[0]
    print(json.dumps({
        "wall_seconds": wall,
        "steps": app.solver.count,
        "particles": int(fluid.get_number_of_particles()),
        "front": float(fluid.x.max()),
    }))
