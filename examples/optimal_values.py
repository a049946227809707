#!/usr/bin/env python3
"""Exact optimal expected discounted returns of Tiger, MiniGrid Corners and MiniGrid Lava.

The yardstick for the oracle planner's returns (`pomdp-coder episode --domain D --episodes N`):
each domain's belief MDP, as DOMAINS.md defines the domain, solved exactly by dynamic
programming, with the agent acting before it has seen anything (the paper's Algorithm 1 plans
its first action from the initial belief). No planner and no sampling: these are the best mean
returns any agent can expect.

    python3 examples/optimal_values.py

Written independently of the domains' oracle programs (each domain's dynamics are restated here
from DOMAINS.md), so it also checks them.
"""
from collections import deque
from itertools import combinations

GAMMA = 0.98
DIRS = [(1, 0), (0, 1), (-1, 0), (0, -1)]  # direction 0 faces +x, 1 faces +y, ...
LEFT, RIGHT, FORWARD = 0, 1, 2  # pickup, drop and toggle change nothing in these grids


def tiger(max_steps=20, accuracy=0.85):
    """LISTEN hears the right side with `accuracy`; opening the other door pays 1 and ends."""
    # A belief is the number of HEAR_LEFT minus HEAR_RIGHT heard so far; values by steps left.
    def p_left(k):
        left, right = accuracy ** abs(k), (1 - accuracy) ** abs(k)
        return left / (left + right) if k >= 0 else right / (left + right)

    value = {k: 0.0 for k in range(-max_steps - 1, max_steps + 2)}
    for _ in range(max_steps):
        new = {}
        for k in value:
            p = p_left(k)
            open_best = max(p, 1 - p)  # open the door the tiger is less likely behind
            hear_left = p * accuracy + (1 - p) * (1 - accuracy)
            listen = GAMMA * (
                hear_left * value.get(k + 1, 0.0) + (1 - hear_left) * value.get(k - 1, 0.0)
            )
            new[k] = max(open_best, listen)
        value = new
    return value[0]


def wall(x, y, size=10):
    return x <= 0 or y <= 0 or x >= size - 1 or y >= size - 1


def step(pose, action):
    x, y, d = pose
    if action == LEFT:
        return (x, y, (d + 3) % 4)
    if action == RIGHT:
        return (x, y, (d + 1) % 4)
    fx, fy = DIRS[d]
    return pose if wall(x + fx, y + fy) else (x + fx, y + fy, d)


def view(pose):
    """The cells of the 3×3 view in front of the agent, its own cell excepted (drawn as the
    agent, so not seen)."""
    x, y, d = pose
    (fx, fy), (rx, ry) = DIRS[d], DIRS[(d + 1) % 4]
    return [
        (x + fx * (2 - j) + rx * (i - 1), y + fy * (2 - j) + ry * (i - 1))
        for i in range(3)
        for j in range(3)
        if (i, j) != (1, 2)
    ]


def solve(start_nodes, outcomes):
    """Value iteration over the belief nodes reachable from `start_nodes`; `outcomes(node,
    action)` lists (probability, reward, next node or None when the episode ends)."""
    nodes, queue, edges = set(start_nodes), deque(start_nodes), {}
    while queue:
        node = queue.popleft()
        edges[node] = [outcomes(node, a) for a in (LEFT, RIGHT, FORWARD)]
        for branch in edges[node]:
            for _, _, nxt in branch:
                if nxt is not None and nxt not in nodes:
                    nodes.add(nxt)
                    queue.append(nxt)
    value = dict.fromkeys(nodes, 0.0)

    def q(branch):
        return sum(p * (r + (GAMMA * value[n] if n is not None else 0.0)) for p, r, n in branch)

    while True:
        delta = 0.0
        for node in nodes:
            best = max(q(b) for b in edges[node])
            delta, value[node] = max(delta, abs(best - value[node])), best
        if delta < 1e-12:
            return value, edges, q


def split(pose, worlds, cell_of):
    """Groups `worlds` by what the agent sees from `pose` (`cell_of(world, cell)`)."""
    groups = {}
    for w in worlds:
        groups.setdefault(tuple(cell_of(w, c) for c in view(pose)), []).append(w)
    return groups.values()


def corners():
    """The goal in one of the four interior corners; the agent at a random interior non-corner
    cell with a random direction, its pose seen only after its first action."""
    goals = [(1, 1), (1, 8), (8, 1), (8, 8)]

    def outcomes(node, action):
        pose, worlds = node
        nxt = step(pose, action)
        reached = [w for w in worlds if w == nxt[:2]]
        out = [(len(reached) / len(worlds), 1.0, None)] if reached else []
        rest = [w for w in worlds if w != nxt[:2]]
        for group in split(nxt, rest, lambda w, c: w == c):
            out.append((len(group) / len(worlds), 0.0, (nxt, frozenset(group))))
        return out

    starts = [
        (x, y, d) for x in range(1, 9) for y in range(1, 9) for d in range(4) if (x, y) not in goals
    ]
    nodes = [(p, frozenset(goals)) for p in starts]
    value, edges, q = solve(nodes, outcomes)
    # One first action for every start (the pose is not known yet), the best one.
    blind = max(sum(q(edges[n][a]) for n in nodes) / len(nodes) for a in (LEFT, RIGHT, FORWARD))
    return blind


def lava():
    """A lava column at x in 2..7 over y 1..8 but for a gap at one y; start (1, 1) facing +x;
    the goal at (8, 8); stepping onto lava ends the episode with nothing."""
    worlds = [(x, gap) for x in range(2, 8) for gap in range(1, 9)]

    def is_lava(w, cell):
        return cell[0] == w[0] and 1 <= cell[1] <= 8 and cell[1] != w[1]

    def outcomes(node, action):
        pose, ws = node
        nxt = step(pose, action)
        burnt = [w for w in ws if is_lava(w, nxt[:2])]
        safe = [w for w in ws if not is_lava(w, nxt[:2])]
        out = [(len(burnt) / len(ws), 0.0, None)] if burnt else []
        if nxt[:2] == (8, 8):
            return out + [(len(safe) / len(ws), 1.0, None)]
        for group in split(nxt, safe, is_lava):
            out.append((len(group) / len(ws), 0.0, (nxt, frozenset(group))))
        return out

    start = ((1, 1, 0), frozenset(worlds))
    value, edges, q = solve([start], outcomes)
    return value[start]


if __name__ == "__main__":
    print(f"{'domain':<18} optimal expected discounted return")
    for name, solver in [("tiger", tiger), ("minigrid-corners", corners), ("minigrid-lava", lava)]:
        print(f"{name:<18} {solver():.4f}")
