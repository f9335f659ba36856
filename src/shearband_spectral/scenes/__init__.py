"""Scenes layer: schema, runner, executors, atomic writers, plots."""
from .schema import Scene, SceneError, load_scene
from .runner import run_scene, shipped_scenes, SceneResults

__all__ = ["Scene", "SceneError", "load_scene", "run_scene", "shipped_scenes", "SceneResults"]
