"""The ``vbicheck init`` text of every vehicle model: its title and its commented
``[vehicle]`` table, apart from the model modules so that ``init`` reads them without
building the case schema (pydantic) or the core (numpy).

Each model module takes its ``TITLE`` and ``TEMPLATE`` from here (see
:mod:`.registry`); :data:`MODELS` is in the order of :data:`.registry.VEHICLE_MODELS`
(a test keeps the two equal).
"""

from __future__ import annotations

from ..errors import InputError

#: Every vehicle model, by its ``model`` value, in the registry's order.
MODELS = ("sprung-mass", "quarter-car", "half-car", "rigid-truck", "tractor-semitrailer")

#: The ``init`` template's title of each model (before " on a 40 m ... bridge").
TITLES = {
    'sprung-mass': 'Sprung mass',
    'quarter-car': 'Quarter car',
    'half-car': 'Half car',
    'rigid-truck': 'Three-axle rigid truck',
    'tractor-semitrailer': 'Five-axle tractor-semitrailer',
}

#: The commented ``[vehicle]`` table of each model's ``init`` template.
TEMPLATES = {
    'sprung-mass': '''\
[vehicle]                      # one mass on one spring-damper standing on the surface
model = "sprung-mass"
mass = 40000.0                 # kg (392 kN)
stiffness = 1.42e7             # N/m (about 3 Hz)
damping = 4.8e4                # N s/m (about 3 % of critical: c / (2 sqrt(k m)))
''',
    'quarter-car': '''\
[vehicle]                      # quarter car, 2 DOF: body on a suspension, axle on a tyre
model = "quarter-car"
body_mass = 36000.0            # kg
axle_mass = 4000.0             # kg
suspension_stiffness = 1.8e7   # N/m
suspension_damping = 1.44e5    # N s/m
tyre_stiffness = 7.2e7         # N/m
tyre_damping = 1.44e5          # N s/m
''',
    'half-car': '''\
[vehicle]                      # two-axle half car, 4 DOF (the paper's Fig. 1, Table 2)
model = "half-car"
body_mass = 36000.0            # kg
pitch_inertia = 144000.0       # kg m^2
axle_spacing = 2.0             # m
cg_position = 0.5              # centre of mass behind the front axle / axle_spacing
axle_masses = [2000.0, 2000.0]           # kg, front then rear
suspension_stiffness = [9.0e6, 9.0e6]    # N/m
suspension_damping = [7.2e4, 7.2e4]      # N s/m
tyre_stiffness = [3.6e7, 3.6e7]          # N/m
tyre_damping = [7.2e4, 7.2e4]            # N s/m
''',
    'rigid-truck': '''\
[vehicle]                      # rigid truck: a bouncing and pitching body on 2 to 6 axles
model = "rigid-truck"          # illustrative three-axle values (steer + tandem), not a
                               # published truck: `vbicheck vehicles list` has cited ones
body_mass = 20000.0            # kg
pitch_inertia = 80000.0        # kg m^2, about the centre of mass
cg_distance = 3.6              # m behind the front axle
axle_positions = [0.0, 4.2, 5.5]                 # m behind the front axle, increasing
axle_masses = [700.0, 1100.0, 1100.0]            # kg, one per axle, front first
suspension_stiffness = [4.0e5, 1.0e6, 1.0e6]     # N/m
suspension_damping = [1.0e4, 2.0e4, 2.0e4]       # N s/m
tyre_stiffness = [1.75e6, 3.5e6, 3.5e6]          # N/m
tyre_damping = [0.0, 0.0, 0.0]                   # N s/m
# groups = [1, 2]              # axles per suspension unit: [1, 2] makes the tandem a
# group_inertia = [200.0]      # walking beam on one suspension, its pitch inertia in kg m^2
#                              # The beam's pitch is damped by its tyres only: with these two
#                              # lines also set tyre_damping = [1.0e4, 1.0e4, 1.0e4] (N s/m)
#                              # above, or [analysis] start = "rest"
''',
    'tractor-semitrailer': '''\
[vehicle]                      # tractor-semitrailer: two bouncing and pitching bodies pinned
model = "tractor-semitrailer"  # at the fifth wheel. Values: VBI-2D 2A3 truck (library id
                               # "cantero-2a3"; `vbicheck vehicles show cantero-2a3`)

[vehicle.tractor]              # steer axle + single or tandem drive (2 or 3 axles)
body_mass = 4500.0             # kg
pitch_inertia = 4604.0         # kg m^2, about the centre of mass
cg_distance = 0.5              # m behind the steer axle
fifth_wheel = 2.65             # m behind the steer axle (at most at the last axle)
axle_positions = [0.0, 3.0]    # m behind the steer axle
axle_masses = [700.0, 1100.0]            # kg, one per axle
suspension_stiffness = [4.0e5, 1.0e6]    # N/m
suspension_damping = [1.0e3, 1.0e3]      # N s/m
tyre_stiffness = [1.75e6, 3.5e6]         # N/m
tyre_damping = [1.0e4, 1.0e4]            # N s/m

[vehicle.trailer]              # 1 to 3 axles; positions behind the trailer's front end
body_mass = 31450.0            # kg
pitch_inertia = 16302.0        # kg m^2
fifth_wheel = 0.0              # kingpin behind the trailer's front end
cg_distance = 6.15             # m
axle_positions = [7.95, 9.05, 10.15]     # m, a tridem
axle_masses = [750.0, 750.0, 750.0]
suspension_stiffness = [7.5e5, 7.5e5, 7.5e5]
suspension_damping = [1.0e3, 1.0e3, 1.0e3]
tyre_stiffness = [3.5e6, 3.5e6, 3.5e6]
tyre_damping = [1.0e4, 1.0e4, 1.0e4]
# groups = [3]                 # the tridem as one walking beam on one suspension
# group_inertia = [200.0]      # kg m^2
''',
}


def check_model(name: str) -> str:
    """``name`` if it is a vehicle model; an :class:`InputError` naming the models otherwise."""
    if name not in TEMPLATES:
        from .library import presets

        hint = (f"; {name} is a library vehicle: write the template of its model, then set "
                f'[vehicle] preset = "{name}" in place of the model\'s keys (vbicheck '
                f"vehicles show {name})" if name in presets() else "")
        raise InputError(f"--vehicle: {name!r}: not a vehicle model; use one of "
                         f"{', '.join(MODELS)}{hint}")
    return name


def template(name: str) -> str:
    """The ``[vehicle]`` table of the ``init`` template of model ``name``."""
    return TEMPLATES[check_model(name)]


def title(name: str) -> str:
    """The ``init`` template's title for model ``name``."""
    return f"{TITLES[check_model(name)]} on a 40 m simply supported bridge"
