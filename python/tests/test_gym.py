"""ofnsim.gym.Env: a gym-style environment, deterministic."""

import numpy as np

from ofnsim.gym import Env

CASE = "scenes/benchmark/run_case3.yaml"


def episode(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    trace = [obs["state"].copy()]
    rewards = []
    info = {}
    for i in range(steps):
        d = obs["goal"]
        # Fly at the goal, climbing for the first 10 s.
        v = 2.0 * d / max(np.linalg.norm(d), 1e-9)
        action = [v[0], v[1], 1.0 if i < 100 else 0.0, 0.0]
        obs, r, term, trunc, info = env.step(action)
        trace.append(obs["state"].copy())
        rewards.append(r)
        if term or trunc:
            break
    return np.array(trace), np.array(rewards), info


def test_same_seed_and_actions_give_the_same_episode():
    env = Env(CASE, ["run.duration=30 s"])
    a = episode(env, 3, 400)
    b = episode(env, 3, 400)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    assert a[2] == b[2]


def test_observations_and_the_end_of_an_episode():
    env = Env(CASE, ["run.duration=5 s"], n_ranges=16)
    obs, info = env.reset()
    assert obs["state"].shape == (13,) and obs["goal"].shape == (3,)
    assert obs["ranges"].shape == (16,) and info["t_s"] == 0.0
    # Hold a climb of 1 m/s for 1 s: 10 guidance periods.
    z0 = obs["state"][2]
    for _ in range(10):
        obs, r, term, trunc, info = env.step([0, 0, 1.0, 0])
    assert info["t_s"] == 1.0
    assert 0.3 < obs["state"][2] - z0 < 1.2
    n = 0
    while not (term or trunc):
        obs, r, term, trunc, info = env.step([0, 0, 0, 0])
        n += 1
    assert truncated_at_timeout(info, trunc) and env.run.status == "timeout"
    assert (obs["ranges"] > 0).all()


def truncated_at_timeout(info, trunc):
    return trunc and info["status"] == "timeout"
