"""Ground gradient, camera sectors with blob size, and the laser, on hand-placed robots."""
import math

import numpy as np
import pytest

from ErDiscrim import RobotWorld


def test_ground_gradient_at_the_centre_and_near_a_corner():
    w = RobotWorld()
    w.add_arena(3000.0, 3000.0)
    w.add_robot("marxbot", 1500.0, 1500.0, 0.0)
    g = w.ground(0)
    r = 0.9 * 85 / (1500 * math.sqrt(2))      # every sensor at 76.5 mm from the centre
    assert g[:4] == pytest.approx([0.5] * 4, abs=1e-6) and g[4] == pytest.approx(r, rel=1e-6)
    # facing away from the centre: the front pair is farther out than the rear pair
    w.set_pose(0, 2500.0, 2500.0, math.pi / 4)
    g = w.ground(0)
    assert g[0] == pytest.approx(g[1], abs=1e-6) and g[2] == pytest.approx(g[3], abs=1e-6)
    assert g[0] > 0.5 > g[2]
    assert g[0] - 0.5 == pytest.approx(0.5 - g[2], abs=1e-6)
    assert g[4] == pytest.approx(1000 * math.sqrt(2) / (1500 * math.sqrt(2)), rel=1e-3)


def test_camera_sectors_and_blob_size():
    w = RobotWorld()
    w.add_robot("marxbot", 0.0, 0.0, math.pi / 2)
    w.add_robot("marxbot", -300.0, 0.0, 0.0)  # due west: 90 deg counter-clockwise of the heading
    cam = w.camera(0, 1)
    assert cam[1] == pytest.approx(0.5) and cam[2] == pytest.approx(0.5)
    assert np.count_nonzero(cam[:8]) == 2
    assert cam[8] == pytest.approx(2 * (math.pi / 2 - math.atan(300 / 85)), rel=1e-6)
    w.set_pose(1, 0.0, 170.0, 0.0)            # touching, straight ahead
    assert w.camera(0, 1)[8] == pytest.approx(0.927, abs=1e-3)


def test_laser_reports_the_nearest_wall_per_sector():
    w = RobotWorld()
    w.add_arena(400.0, 400.0)
    w.add_robot("khepera", 200.0, 77.5, 0.0)  # 50 mm gap to the bottom wall
    las = w.laser(0, 4)                        # sectors from -180: [-180,-90) [-90,0) [0,90) [90,180)
    assert las[1] == pytest.approx(((100 - 50) / 100) ** 3)
    assert las[0] == 0.0 and las[2] == 0.0 and las[3] == 0.0
    with pytest.raises(ValueError):
        w.laser(0, 9)
