#!/usr/bin/env python3
"""The first map merge's transform against ground truth.

Usage: merge_transform_error.py GROUNDTRUTH FIRST_TRAJECTORY SECOND_STATS

The loaded map's world is the camera of its first keyframe (the first pose of the first run's
trajectory.txt); the absorbed map's world is the camera of its first keyframe
(first_merge_origin_timestamp in the second run's stats.json). So the true T_kept_absorbed is
T_gt(first)^-1 T_gt(origin), compared with first_merge_translation_* / first_merge_rotation_*.
"""
import json
import math
import sys


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def rotate(q, v):
    x, y, z, _ = quat_mul(quat_mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def inverse(pose):
    t, q = pose
    qi = (-q[0], -q[1], -q[2], q[3])
    ti = rotate(qi, t)
    return ((-ti[0], -ti[1], -ti[2]), qi)


def compose(a, b):
    ta, qa = a
    tb, qb = b
    r = rotate(qa, tb)
    return ((ta[0] + r[0], ta[1] + r[1], ta[2] + r[2]), quat_mul(qa, qb))


def from_rotation_vector(t, r):
    angle = math.sqrt(sum(c * c for c in r))
    if angle < 1e-12:
        return (tuple(t), (0.0, 0.0, 0.0, 1.0))
    s = math.sin(angle / 2) / angle
    return (tuple(t), (r[0] * s, r[1] * s, r[2] * s, math.cos(angle / 2)))


def read_tum(path):
    poses = []
    for line in open(path):
        fields = line.split()
        if fields and not fields[0].startswith('#'):
            v = [float(f) for f in fields[:8]]
            poses.append((v[0], (tuple(v[1:4]), tuple(v[4:8]))))
    return poses


def at(poses, timestamp):
    stamp, pose = min(poses, key=lambda p: abs(p[0] - timestamp))
    if abs(stamp - timestamp) > 0.02:
        sys.exit(f'no ground truth within 0.02 s of {timestamp}')
    return pose


def main():
    ground_truth = read_tum(sys.argv[1])
    first = read_tum(sys.argv[2])
    counters = json.load(open(sys.argv[3]))['summary']['tracker']
    if 'first_merge_timestamp' not in counters:
        sys.exit(f'{sys.argv[3]}: no merge')
    truth = compose(inverse(at(ground_truth, first[0][0])),
                    at(ground_truth, counters['first_merge_origin_timestamp']))
    estimate = from_rotation_vector(
        [counters[f'first_merge_translation_{a}'] for a in 'xyz'],
        [counters[f'first_merge_rotation_{a}'] for a in 'xyz'])
    error_t, error_q = compose(inverse(truth), estimate)
    angle = 2 * math.degrees(math.acos(min(1.0, abs(error_q[3]))))
    print(f'merge at t = {counters["first_merge_timestamp"]:.6f}, absorbed map origin at '
          f't = {counters["first_merge_origin_timestamp"]:.6f}; true translation '
          f'{math.sqrt(sum(c * c for c in truth[0])):.4f} m; error '
          f'{math.sqrt(sum(c * c for c in error_t)):.4f} m, {angle:.3f} deg')


if __name__ == '__main__':
    main()
