"""A gym-style environment over ofnsim for learning-based planners, without a gym dependency:
``reset(seed) -> (obs, info)`` and ``step(action) -> (obs, reward, terminated, truncated,
info)``, Gymnasium's signatures (docs/python.md, "Learning").

The agent flies as the guidance plug-in: the environment sets the scenario's guidance to a
Python plug-in (``python:ofnsim.gym:ExternalCommand``) whose command is the agent's action, and
each ``step`` runs one guidance period of the kernel. The rest of the scenario (vehicle,
controller, sensors, scene, mission, events) is flown as given. Deterministic: the same
scenario, seed and actions give the same observations, rewards and run.

action: [vx, vy, vz, yaw_rate] (m/s, rad/s), the velocity the vehicle is to hold from this
guidance tick to the next (the command's position is the navigation position at the tick plus
the velocity's integral), clipped to ``max_speed`` / ``max_yaw_rate``.

observation (dict of numpy arrays):
  ``state``   [p_W (3), v_W (3), q_WB (w, x, y, z), w_B (3)]: the vehicle's true state at the
              start of the next tick (a nav sensor's noise is not in it);
  ``goal``    the final waypoint minus p_W [m];
  ``lidar``   the LIDAR points delivered during the step (ofnsim.LIDAR_POINT_DTYPE);
  ``ranges``  the ranges of the last ``n_ranges`` of those points, padded with inf (a
              fixed-size vector) [m].
reward: the decrease of the distance to the final waypoint over the step [m], minus
``collision_penalty`` at a collision.
"""

import itertools

import numpy as np

import ofnsim

_instances = {}
_ids = itertools.count(1)


class ExternalCommand:
    """The guidance plug-in the environment flies: its command is the action the environment
    gave it (its guidance section's ``env_id`` names the environment)."""

    def __init__(self, config):
        g = config["guidance"]
        self.action = np.zeros(4)
        self.p0 = None
        self.yaw0 = float(config["mission"]["start_yaw"])
        self.t0 = 0.0
        self.v = np.zeros(3)
        self.r = 0.0
        _instances[int(g["env_id"])] = self

    def step(self, inputs):
        nav = inputs.nav
        self.t0 = inputs.t_s
        self.p0 = nav.p_W.copy()
        q = nav.q_WB
        self.yaw0 = float(np.arctan2(2 * (q[0] * q[3] + q[1] * q[2]),
                                     1 - 2 * (q[2] ** 2 + q[3] ** 2)))
        self.v = np.asarray(self.action[:3], dtype=float)
        self.r = float(self.action[3])
        return 0

    def sample(self, t):
        if self.p0 is None:
            return None
        dt = t - self.t0
        return (self.p0 + self.v * dt, self.v, np.zeros(3), self.yaw0 + self.r * dt, self.r)


class Env:
    """The environment (see the module's docstring). ``scenario`` and ``overrides`` as for
    ofnsim.run; the scenario's guidance section is replaced."""

    def __init__(self, scenario, overrides=None, max_speed=3.0, max_yaw_rate=0.5, n_ranges=64,
                 collision_penalty=100.0):
        self.env_id = next(_ids)
        sets = ofnsim._overrides(overrides)
        sets.append('guidance={plugin: "python:ofnsim.gym:ExternalCommand", env_id: %d}'
                    % self.env_id)
        self._sim = ofnsim.Simulation(scenario, sets)
        self.max_speed = float(max_speed)
        self.max_yaw_rate = float(max_yaw_rate)
        self.n_ranges = int(n_ranges)
        self.collision_penalty = float(collision_penalty)
        self._plugin = None
        self.run = None  #: the finished run (ofnsim.Run) once an episode has ended

    def reset(self, seed=None, options=None):
        """Starts an episode (seed None: the scenario's run.seed); returns (obs, info)."""
        self.run = None
        self._sim.reset(seed)
        # The instance of the simulation reset() flies (the latest one created).
        self._plugin = _instances.pop(self.env_id)
        self._goal = np.asarray(self._sim.waypoints[-1], dtype=float)
        obs = self._observe(np.zeros(0, dtype=ofnsim.LIDAR_POINT_DTYPE))
        self._dist = float(np.linalg.norm(obs["goal"]))
        return obs, {"t_s": self._sim.t_s}

    def step(self, action):
        """Holds `action` for one guidance period; returns (obs, reward, terminated, truncated,
        info). At the end of an episode info has the run's "status" and self.run its Run."""
        if self._plugin is None:
            raise RuntimeError("Env: call reset() first")
        a = np.asarray(action, dtype=float).reshape(4)
        # A non-finite action is flown as it is: the kernel ends the run with status error.
        v = a[:3]
        n = float(np.linalg.norm(v))
        if np.isfinite(n) and n > self.max_speed:
            v = v * (self.max_speed / n)
        r = np.clip(a[3], -self.max_yaw_rate, self.max_yaw_rate)
        self._plugin.action = np.array([v[0], v[1], v[2], r])
        going = self._sim.step(self._sim.guidance_period_ticks)
        obs = self._observe(self._sim.lidar())
        dist = float(np.linalg.norm(obs["goal"]))
        reward = self._dist - dist
        self._dist = dist
        info = {"t_s": self._sim.t_s}
        terminated = truncated = False
        if not going:
            self.run = self._sim.finish()
            self._plugin = None
            status = self.run.status
            info["status"] = status
            terminated = status in ("arrived", "collision", "error")
            truncated = status in ("timeout", "interrupted")
            if status == "collision":
                reward -= self.collision_penalty
        return obs, reward, terminated, truncated, info

    def close(self):
        self._sim.close()

    def _observe(self, points):
        s = self._sim.state()
        state = np.concatenate([s["p_W"], s["v_W"], s["q_WB"], s["w_B"]])
        ranges = np.full(self.n_ranges, np.inf)
        if len(points):
            last = points["range"][-self.n_ranges:]
            ranges[: len(last)] = last
        return {"state": state, "goal": self._goal - s["p_W"], "lidar": points, "ranges": ranges}
