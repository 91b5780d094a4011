"""Output channels: their names, SI units and plain-words meanings.

A channel is ``<kind>_<dof>`` (kind ``disp``, ``vel`` or ``acc``; dof ``y1``..``y6`` or
``theta1``..``theta6`` of the 12-DOF model), the dynamic transmission error ``dte``, the mesh
force ``mesh_force``, a channel of the drive (``DRIVE_CHANNELS``: the shaft speed an encoder at
station 1 reads and the load torque applied) or of the sensor path (``acc_housing``, ``tacho``).
"""

from __future__ import annotations

DEFAULT_CHANNELS = ("acc_y1", "acc_y3", "acc_y4", "acc_y6", "acc_y2", "acc_y5", "dte", "mesh_force")
#: Channels of the drive, recorded when requested (gearlib.dynamics.simulate): as MCC5-THU records them.
DRIVE_CHANNELS = ("speed_rpm_actual", "load_torque_Nm")
#: Channels of the sensor path (gearlib.sensors), added after the requested ones when it is on.
SENSOR_CHANNELS = ("acc_housing", "tacho")
#: Columns of a signals file that are not vibration: the time, the tacho's pulse train and the drive's channels.
NOT_VIBRATION = ("time_s", "tacho", *DRIVE_CHANNELS)

_UNITS = {
    ("disp", "y"): "m", ("vel", "y"): "m/s", ("acc", "y"): "m/s^2",
    ("disp", "theta"): "rad", ("vel", "theta"): "rad/s", ("acc", "theta"): "rad/s^2",
}
_DISKS = {
    1: "pinion-shaft bearing station 1", 2: "pinion (disk 2)", 3: "pinion-shaft bearing station 3",
    4: "gear-shaft bearing station 4", 5: "gear (disk 5)", 6: "gear-shaft bearing station 6",
}
_KINDS = {"disp": "displacement", "vel": "velocity", "acc": "acceleration"}
# the short names of the stations in axis labels
_DOF_NAMES = {"1": "bearing 1", "2": "pinion", "3": "bearing 3", "4": "bearing 4",
              "5": "gear", "6": "bearing 6"}


def channel_unit(name: str) -> str:
    """SI unit of an output channel (``time_s``, ``<kind>_<dof>``, ``dte``, ``mesh_force``, ``SENSOR_CHANNELS``)."""
    if name == "time_s":
        return "s"
    if name == "dte":
        return "m"
    if name == "mesh_force":
        return "N"
    if name == "acc_housing":
        return "m/s^2"
    if name == "tacho":
        return "V"
    if name == "speed_rpm_actual":
        return "rpm"
    if name == "load_torque_Nm":
        return "N·m"
    kind, dof = name.split("_", 1)
    return _UNITS[(kind, dof.rstrip("0123456789"))]


def channel_description(channel: str) -> str:
    """Plain-words meaning of a channel name (``acc_y1``, ``dte``, ``mesh_force``...)."""
    if channel == "dte":
        return "dynamic transmission error along the line of action"
    if channel == "mesh_force":
        return "dynamic mesh force along the line of action"
    if channel == "acc_housing":
        return ("housing acceleration along the line of action: the bearing forces through the housing's "
                "resonances (sensor.housing)")
    if channel == "speed_rpm_actual":
        return ("actual speed of the pinion shaft at station 1, where an encoder reads it: the profile's n(t) plus "
                "(60 / 2 pi) dtheta1/dt")
    if channel == "load_torque_Nm":
        return "load torque T_e(t) applied on the gear shaft (station 6; simulation.load_torque)"
    if channel == "tacho":
        return "once-per-revolution tachometer pulse of the pinion shaft (station 1; sensor.tachometer)"
    kind, _, dof = channel.partition("_")
    if kind in _KINDS and dof[:1] == "y" and dof[1:].isdigit() and int(dof[1:]) in _DISKS:
        return f"transverse {_KINDS[kind]} (along the line of action) of the {_DISKS[int(dof[1:])]}"
    if kind in _KINDS and dof.startswith("theta") and dof[5:].isdigit() and int(dof[5:]) in _DISKS:
        return f"angular {_KINDS[kind]} of the {_DISKS[int(dof[5:])]}"
    return channel


def channel_label(channel: str) -> str:
    """Readable axis label with SI unit, e.g. ``pinion acceleration acc_y2 [m/s^2]``."""
    unit = channel_unit(channel)
    if channel == "dte":
        return f"transmission error u [{unit}]"
    if channel == "mesh_force":
        return f"mesh force F_m [{unit}]"
    if channel == "speed_rpm_actual":
        return f"pinion-shaft speed n {channel} [{unit}]"
    if channel == "load_torque_Nm":
        return f"load torque T_e {channel} [{unit}]"
    kind, _, dof = channel.partition("_")
    return f"{_DOF_NAMES.get(dof[-1], dof)} {_KINDS[kind]} {channel} [{unit}]"
