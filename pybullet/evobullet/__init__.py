"""PyBullet locomotors with rewards and terminations suited to evolutionary strategies.

``import evobullet`` registers, next to the stock ids of pybullet-envs-gymnasium
(which keep their reinforcement-learning rewards), five ids in the ``evorobotpy``
namespace:

    evorobotpy/HopperBulletEnv-v0       evorobotpy/Walker2DBulletEnv-v0
    evorobotpy/HalfCheetahBulletEnv-v0  evorobotpy/AntBulletEnv-v0
    evorobotpy/HumanoidBulletEnv-v0

Both families can be made side by side in one process::

    import gymnasium, evobullet
    stock = gymnasium.make("HopperBulletEnv-v0")
    evo = gymnasium.make("evorobotpy/HopperBulletEnv-v0")

Importing registers ids only; PyBullet itself is loaded when the first
environment is made.
"""
import gymnasium
import pybullet_envs_gymnasium  # noqa: F401  (registers the stock ids)

NAMESPACE = "evorobotpy"
EPISODE_STEPS = 1000

#: id -> class name in evobullet.locomotion
EVOLUTION_IDS = {
    f"{NAMESPACE}/HopperBulletEnv-v0": "EvoHopperEnv",
    f"{NAMESPACE}/Walker2DBulletEnv-v0": "EvoWalker2DEnv",
    f"{NAMESPACE}/HalfCheetahBulletEnv-v0": "EvoHalfCheetahEnv",
    f"{NAMESPACE}/AntBulletEnv-v0": "EvoAntEnv",
    f"{NAMESPACE}/HumanoidBulletEnv-v0": "EvoHumanoidEnv",
}


def _register_all():
    for env_id, class_name in EVOLUTION_IDS.items():
        if env_id not in gymnasium.registry:  # re-importing must not warn
            gymnasium.register(id=env_id, entry_point=f"evobullet.locomotion:{class_name}",
                               max_episode_steps=EPISODE_STEPS)


_register_all()
