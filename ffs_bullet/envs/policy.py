"""Any registered controller as a policy of the environment: ``controller_policy(name, env)``.

The policy decides what the controller would decide in ``ffs-bullet run``, from what it would
see there: the session's own observation (float64, scan hit flags, raw readings), not the
float32 observation dictionary, and at each new episode it resets the controller with that
episode's task and controller stream (binding the privileged oracle to the floor plan). Its
action carries the decision's heading and step unchanged, so the trajectory equals ``run``'s
bit for bit; a decision that ends the trial (FFS's ``looping``) ends the episode through
:meth:`RadioSearchEnv.end_episode`.

It may be made before or after ``reset``; it finds the episode through ``env.unwrapped``.
"""

from __future__ import annotations

import numpy as np

from ..controllers import make_controller
from ..errors import InputError
from ..experiments.trial import model_config
from ..motion.kinematics import wrap_angle


class ControllerPolicy:
    """``policy(obs, info) -> action`` for one environment (module docstring)."""

    def __init__(self, name: str, env, params: dict | None = None):
        self.env = env.unwrapped
        if not hasattr(self.env, "end_episode"):
            raise InputError(f"expected a RadioSearchEnv, got {type(self.env).__name__}", key="env")
        self.controller = make_controller(name, dict(params or {}))
        self._session = None

    def __call__(self, obs=None, info=None) -> np.ndarray:
        session = self.env.session
        if session is None:
            raise RuntimeError("reset the environment before asking its policy")
        if session is not self._session:
            self.controller.reset(session.task, session.streams["controller"])
            if self.controller.privileged:
                self.controller.bind_world(session.plan, session.source, radio=model_config(session.settings))
            self._session = session
        decision = self.controller.decide(session.observation)
        if decision.done:
            self.env.end_episode(decision.reason or "controller_done", decision.info)
            return np.array([0.0, 0.0])
        heading = decision.heading if -np.pi <= decision.heading <= np.pi else wrap_angle(decision.heading)
        if decision.step_length > self.env.max_step_length:
            raise InputError(f"controller '{self.controller.name}' asks for a {decision.step_length:g} m step: "
                             f"expected at most the environment's {self.env.max_step_length:g} m "
                             f"(make it with a larger max_step_length)", key="max_step_length")
        return np.array([heading, decision.step_length], dtype=np.float64)


def controller_policy(name: str, env, params: dict | None = None) -> ControllerPolicy:
    """The registered controller ``name`` (with parameter overrides ``params``) as a policy of
    ``env`` (a RadioSearchEnv, wrapped or not)."""
    return ControllerPolicy(name, env, params)
