"""A reactive guidance plug-in in Python: a potential field in the horizontal plane and a climb
over what the LIDAR sees ahead. An example of the plug-in interface (docs/python.md), not a
planner with guarantees: a potential field has local minima (a wall too tall to climb stops it).

Fly it:
    build/ofnsim run scenes/benchmark/run_case3.yaml \
        --set 'guidance={plugin: "python:python/examples/potential_field.py:PotentialField"}' \
        --out runs/pf3
    build/ofnsim bench --cases 3 --guidance python:python/examples/potential_field.py:PotentialField
or from Python: ofnsim.run("scenes/benchmark/run_case3.yaml", {"guidance": {"plugin": ...}}).

Every number is SI (m, m/s, m/s^2); the guidance section's keys (all optional) are below.
"""

import math

import numpy as np


class PotentialField:
    def __init__(self, config):
        g = dict(config.get("guidance", {}))
        g.pop("plugin", None)
        # The benchmark's limits (bench.yaml): 10 ft/s horizontal, 5 ft/s vertical, 1.64 ft/s^2.
        self.speed = float(g.pop("speed", 3.0))
        self.climb_rate = float(g.pop("climb_rate", 1.5))
        self.accel = float(g.pop("accel", 0.45))
        # Clearances kept from the LIDAR hits: the benchmark's box (25 ft, 19.8 ft) plus margins.
        self.clear_h = float(g.pop("clearance_horizontal", 7.62 + 2.0))
        self.clear_v = float(g.pop("clearance_vertical", 6.04 + 2.0))
        self.repulsion = float(g.pop("repulsion", 4.0))  # [m^2/s]: speed = k (1/d - 1/R)
        self.lookahead = float(g.pop("lookahead", 40.0))  # [m] obstacles ahead that set the climb
        if g:
            raise ValueError("unknown guidance keys: " + ", ".join(sorted(g)))
        m = config["mission"]
        self.waypoints = [np.asarray(w, dtype=float) for w in m["waypoints"]]
        self.tolerance = float(m["arrival_tolerance"])
        self.arrival_speed = float(m["arrival_speed"])
        self.yaw = float(m["start_yaw"])
        self.dt = float(config["run"]["guidance_period_s"])
        self.wp = 0
        self.hits = np.empty((0, 3))
        self.keys = set()
        self.p_ref = None
        self.v_cmd = np.zeros(3)
        self.a_cmd = np.zeros(3)
        self.t0 = 0.0
        self.z_target = float("nan")

    # The host's calls -------------------------------------------------------------------------

    def step(self, inputs):
        nav = inputs.nav
        p, v = nav.p_W, nav.v_W
        if self.p_ref is None:
            self.p_ref = p.copy()
            self.t0 = inputs.t_s
        self._remember(inputs.points)
        goal = self.waypoints[self.wp]
        if np.linalg.norm(goal - p) < self.tolerance:
            if self.wp + 1 < len(self.waypoints):
                self.wp += 1
                goal = self.waypoints[self.wp]
            elif np.linalg.norm(v) < self.arrival_speed:
                self._command(inputs.t_s, np.zeros(3))
                return 1  # arrived
        self._command(inputs.t_s, self._desired_velocity(p, goal))
        return 0

    def sample(self, t):
        if self.p_ref is None:
            return None
        tau = t - self.t0
        v = self.v_cmd + self.a_cmd * tau
        return (self.p_ref + self.v_cmd * tau + 0.5 * self.a_cmd * tau * tau, v, self.a_cmd,
                self.yaw, 0.0)

    def log_columns(self):
        return ["z_target_m", "hits_remembered"]

    def log_values(self):
        return [self.z_target, float(len(self.hits))]

    def summary(self):
        return {"planner": "potential_field", "hits_remembered": int(len(self.hits))}

    # The planner ------------------------------------------------------------------------------

    def _remember(self, points):
        """Keeps the LIDAR hits, one per 0.5 m cell."""
        if len(points) == 0:
            return
        hit = points["point_W"][points["hit"] == 1]
        new = []
        for q in hit:
            key = tuple(np.floor(q / 0.5).astype(int))
            if key not in self.keys:
                self.keys.add(key)
                new.append(q)
        if new:
            self.hits = np.vstack([self.hits, np.asarray(new)])

    def _desired_velocity(self, p, goal):
        to_goal = goal[:2] - p[:2]
        dist = float(np.linalg.norm(to_goal))
        u = to_goal / dist if dist > 1e-6 else np.zeros(2)
        # Attraction: the cruise speed, slowing to stop at the goal within the acceleration.
        v_xy = u * min(self.speed, math.sqrt(2.0 * self.accel * dist))
        z_target = float(goal[2])
        if len(self.hits):
            d_xy = self.hits[:, :2] - p[:2]
            along = d_xy @ u
            across = np.abs(d_xy[:, 0] * u[1] - d_xy[:, 1] * u[0])
            # The climb: clear everything in the corridor ahead by the vertical clearance.
            ahead = (along > -self.clear_h) & (along < self.lookahead) & (across < self.clear_h)
            if ahead.any():
                z_target = max(z_target, float(self.hits[ahead, 2].max()) + self.clear_v)
                # Slow down so that the climb ends before the horizontal clearance.
                deficit = z_target - p[2]
                first = float(along[ahead & (along > 0)].min()) if (ahead & (along > 0)).any() else 0.0
                if deficit > 0.5 and first > 0:
                    t_climb = deficit / self.climb_rate
                    room = max(0.0, first - self.clear_h)
                    v_xy = v_xy * min(1.0, room / (t_climb * self.speed + 1e-9))
            # Repulsion from hits that are close and not safely below.
            d = np.linalg.norm(d_xy, axis=1)
            near = (d < self.clear_h) & (self.hits[:, 2] > p[2] - self.clear_v) & (d > 1e-3)
            if near.any():
                push = -(d_xy[near] / d[near, None]) * (
                    self.repulsion * (1.0 / d[near] - 1.0 / self.clear_h))[:, None]
                v_xy = v_xy + push.sum(axis=0) / max(1, near.sum()) ** 0.5
        n = float(np.linalg.norm(v_xy))
        if n > self.speed:
            v_xy *= self.speed / n
        self.z_target = z_target
        vz = float(np.clip(0.8 * (z_target - p[2]), -self.climb_rate, self.climb_rate))
        return np.array([v_xy[0], v_xy[1], vz])

    def _command(self, t, v_des):
        """The reference: constant acceleration over the next guidance period, towards the
        desired velocity within the acceleration limit (the controller tracks p, v and a)."""
        tau = t - self.t0
        self.p_ref = self.p_ref + self.v_cmd * tau + 0.5 * self.a_cmd * tau * tau
        self.v_cmd = self.v_cmd + self.a_cmd * tau
        dv = v_des - self.v_cmd
        n = float(np.linalg.norm(dv))
        limit = self.accel * self.dt
        if n > limit:
            dv *= limit / n
        self.a_cmd = dv / self.dt
        self.t0 = t
