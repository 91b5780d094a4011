"""Channel names, units and labels."""

import pytest

from gearlib.core.channels import channel_description, channel_label, channel_unit


@pytest.mark.parametrize("channel, label", [("acc_y2", "pinion acceleration acc_y2 [m/s^2]"),
                                            ("vel_theta5", "gear velocity vel_theta5 [rad/s]"),
                                            ("dte", "transmission error u [m]"),
                                            ("mesh_force", "mesh force F_m [N]")])
def test_channel_label(channel, label):
    assert channel_label(channel) == label


def test_sensor_path_channels_units_and_descriptions():
    assert (channel_unit("acc_housing"), channel_unit("tacho")) == ("m/s^2", "V")
    assert "housing" in channel_description("acc_housing") and "tacho" in channel_description("tacho")
