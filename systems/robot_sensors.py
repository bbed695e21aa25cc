"""The sensors a robot module declares, built into its station: planar LIDARs, a wrist camera, LIDAR localisation.

A robot module says where its sensors sit and at what rate
(:class:`~groundplan.robots.base.LidarMount`,
:class:`~groundplan.robots.base.WristCameraMount`,
:class:`~groundplan.robots.base.LidarLocalisationMount`); the Drake Systems
behind them live here, in systems/, so robots/ never imports the Drake
layer above it. The outputs come back by the names the diagram exports.
"""

from __future__ import annotations

from typing import Mapping

from ..robots.base import RobotModel, RobotModule
from ..worlds.scenario import Scenario
from ..worlds.table_scene import world_blocks
from .lidar import LidarSpec, PlanarLidar
from .lidar_localisation import LidarLocaliser
from .wrist_perception import WristPerception

SENSOR_PHASE_S = 0.01
"""Sensors (LIDAR, camera, projection) sample at 0.01 s + k / rate: never at the same instant as a control
tick, as unsynchronised hardware does, so a scan's cost never delays a command."""


def add_lidars(builder, plant, scene_graph, robot: RobotModule, model: RobotModel, scenario: Scenario,
               seed: int) -> dict[str, PlanarLidar]:
    """The robot's planar LIDARs, configured by the scenario's ``lidar`` section (a mount's own rate wins)."""
    lidars = {}
    for name, mount in robot.lidar_mounts(scenario).items():
        cfg = scenario.lidar
        spec = LidarSpec(fov_deg=cfg.fov_deg, rays=cfg.rays, range_max=cfg.range_max, noise_std=cfg.noise_std,
                         rate_hz=mount.rate_hz or cfg.rate_hz, phase_s=SENSOR_PHASE_S, height=mount.height)
        body = plant.GetBodyByName(mount.body, model.instance)
        lidars[name] = lidar = builder.AddNamedSystem(f"lidar_{name}", PlanarLidar(
            plant, scene_graph, body, X_BS=mount.X_BS(), spec=spec, seed=seed))
        builder.Connect(scene_graph.get_query_output_port(), lidar.GetInputPort("geometry_query"))
    return lidars


def add_wrist_camera(builder, plant, scene_graph, robot: RobotModule, model: RobotModel, scenario: Scenario,
                     seed: int) -> Mapping:
    """The wrist camera's block perception, if the robot has one: ``detections``, ``scan_count``,
    ``scan_camera``."""
    mount = robot.wrist_camera()
    if mount is None:
        return {}
    world = scenario.world_data
    camera = builder.AddNamedSystem("wrist_camera", WristPerception(
        plant, scene_graph, mount.body, mount.X_BC, world, model_instance=model.instance,
        mode=world.camera.mode, seed=seed, blocks=world_blocks(plant, world)))
    builder.Connect(scene_graph.get_query_output_port(), camera.GetInputPort("geometry_query"))
    builder.Connect(mount.scan_request, camera.GetInputPort("scan_request"))
    return {name: camera.GetOutputPort(name) for name in ("detections", "scan_count", "scan_camera")}


def add_localisation(builder, plant, robot: RobotModule, model: RobotModel, scenario: Scenario,
                     sensors: Mapping, lidars: Mapping[str, PlanarLidar], seed: int, meshcat=None) -> Mapping:
    """ICP localisation on the robot's LIDAR, if it localises itself: ``localisation``, ``pose_estimate``."""
    mount = robot.lidar_localisation(scenario)
    if mount is None or mount.lidar not in sensors:
        return {}
    lidar, joint, start = lidars[mount.lidar], model.joints[mount.planar_joint], scenario.start
    localiser = builder.AddNamedSystem("localiser", LidarLocaliser(
        scenario.world_data.corridor_map.segments, lidar.spec.angles(), lidar.X_BS(),
        plant.num_multibody_states(), joint.position_start(), joint.velocity_start(), plant.num_positions(),
        (start.x, start.y, start.yaw), lidar.spec.rate_hz, lidar.spec.phase_s + 0.002,
        (robot.tag.tag_id, robot.tag.X_BT), seed=seed, meshcat=meshcat, outline=mount.outline))
    builder.Connect(sensors[mount.lidar], localiser.GetInputPort("ranges"))
    builder.Connect(plant.get_state_output_port(), localiser.GetInputPort("plant_state"))
    return {"localisation": localiser.GetOutputPort("detections"), "pose_estimate": localiser.GetOutputPort("estimate")}


def add_robot_sensors(builder, plant, scene_graph, robot: RobotModule, model: RobotModel, scenario: Scenario,
                      seed: int, meshcat=None) -> dict:
    """Every sensor and estimator of the robot, by exported name (the robot's own first: joint encoders)."""
    sensors = dict(robot.add_sensors(builder, plant, scene_graph, model, scenario, seed))
    lidars = add_lidars(builder, plant, scene_graph, robot, model, scenario, seed)
    sensors.update({name: lidar.GetOutputPort("ranges") for name, lidar in lidars.items()})
    sensors.update(add_wrist_camera(builder, plant, scene_graph, robot, model, scenario, seed))
    sensors.update(add_localisation(builder, plant, robot, model, scenario, sensors, lidars, seed, meshcat))
    return sensors
