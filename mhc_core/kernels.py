"""Compiled per-step kernels: observations, tracking errors, the drift check, directive
placement, the physics step's last-substep copy and divergence check, and the kinematics readout.

At 128 humanoids numpy spends most of these steps in call overhead and temporaries (~60 calls a
step over arrays of a few hundred numbers per humanoid); one pass per humanoid in compiled code
does the same arithmetic in a fraction of the time (issue 3: the env step against raw physics).
The arithmetic follows the numpy versions operation by operation, so the observations are the
same numbers bit for bit (tests/test_env_fast_paths.py checks them against slow references).

Compiled on first use and cached beside this file (numba's cache=True): a few seconds once.
"""
from __future__ import annotations

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c rounded once (LLVM's fma)."""
    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fma = cgutils.get_or_insert_function(builder.module, ir.FunctionType(f64, [f64] * 3), "llvm.fma.f64")
        return builder.call(fma, args)
    return types.float64(types.float64, types.float64, types.float64), codegen


@numba.njit(**_JIT)
def _turn(x, y, c, s):
    """(x, y) rotated by the unit complex number c + i s, as numpy's complex product rounds it on
    this machine kind (fused multiply-adds: bit-identical observations to R.turn_xy's)."""
    return _fma(x, c, -(y * s)), _fma(x, s, y * c)


@numba.njit(**_JIT)
def proprioception_into(out, body_pos, body_mat, linvel, angvel, hc, hs):
    """out (n, 259) float32: root height, then 86 vectors turned into the heading frame: the root's
    first two rotation-matrix columns, root-relative body positions, every body's two columns,
    body linear and angular velocities. hc + i hs: minus each root's heading (BodyState.heading_turn)."""
    n, nb = body_pos.shape[0], body_pos.shape[1]
    for i in range(n):
        c, s = hc[i], hs[i]
        out[i, 0] = body_pos[i, 0, 2]
        j = 1
        for col in range(2):
            x, y = _turn(body_mat[i, 0, 0, col], body_mat[i, 0, 1, col], c, s)
            out[i, j], out[i, j + 1], out[i, j + 2] = x, y, body_mat[i, 0, 2, col]
            j += 3
        for b in range(1, nb):
            x, y = _turn(body_pos[i, b, 0] - body_pos[i, 0, 0], body_pos[i, b, 1] - body_pos[i, 0, 1], c, s)
            out[i, j], out[i, j + 1], out[i, j + 2] = x, y, body_pos[i, b, 2] - body_pos[i, 0, 2]
            j += 3
        for b in range(nb):
            for col in range(2):
                x, y = _turn(body_mat[i, b, 0, col], body_mat[i, b, 1, col], c, s)
                out[i, j], out[i, j + 1], out[i, j + 2] = x, y, body_mat[i, b, 2, col]
                j += 3
        for v in (linvel, angvel):
            for b in range(nb):
                x, y = _turn(v[i, b, 0], v[i, b, 1], c, s)
                out[i, j], out[i, j + 1], out[i, j + 2] = x, y, v[i, b, 2]
                j += 3


@numba.njit(**_JIT)
def directive_window_into(obs, col, step, values, ids, t, window, mask, root, hc, hs, frame_free_start,
                          frame_free_stop, global_start):
    """Observation rows obs[r] (C-contiguous, float32) from column col, `step` numbers per window
    step: humanoid ids[r]'s directive rows values[ids[r], t + window[k]] in the character's frame
    (root (n, 3), hc + i hs: row r's root and minus its heading). Per step: the 5 root 3-vectors
    (position relative to the root in xy, height absolute, 6D orientation, linear and angular
    velocity) turned; the frame-free block copied; the global body positions relative to the
    root, turned. Masked positions are zeroed (the rest of a row is zero where masked already).
    values (N, T, D), t (N,) and mask (N, D) are the env's, all humanoids'."""
    n_free = frame_free_stop - frame_free_start
    n_bodies = (values.shape[2] - global_start) // 3
    for i in range(obs.shape[0]):
        h = ids[i]
        c, s, m, o = hc[i], hs[i], mask[h], obs[i]
        mx, my = np.float64(m[0]), np.float64(m[1])
        rx, ry, rz = root[i, 0], root[i, 1], root[i, 2]
        for k in range(window.shape[0]):
            row = values[h, t[h] + window[k]]
            j = col + k * step
            x, y = _turn((np.float64(row[0]) - rx) * mx, (np.float64(row[1]) - ry) * my, c, s)
            o[j], o[j + 1], o[j + 2] = x, y, row[2]
            for v in range(1, 5):
                x, y = _turn(np.float64(row[3 * v]), np.float64(row[3 * v + 1]), c, s)
                o[j + 3 * v], o[j + 3 * v + 1], o[j + 3 * v + 2] = x, y, row[3 * v + 2]
            j += 15
            for d in range(n_free):
                o[j + d] = row[frame_free_start + d]
            j += n_free
            for b in range(n_bodies):
                g = global_start + 3 * b
                gx = (np.float64(row[g]) - rx) * np.float64(m[g])
                gy = (np.float64(row[g + 1]) - ry) * np.float64(m[g + 1])
                gz = (np.float64(row[g + 2]) - rz) * np.float64(m[g + 2])
                x, y = _turn(gx, gy, c, s)
                o[j], o[j + 1], o[j + 2] = x, y, gz
                j += 3


@numba.njit(**_JIT)
def mask_view_into(obs, col, mask, ids, index):
    """obs[r, col:col + len(index)] = humanoid ids[r]'s mask at `index`, as 0/1 (a fancy-index
    gather and cast took 40 us a step)."""
    for r in range(obs.shape[0]):
        m = mask[ids[r]]
        for d in range(index.shape[0]):
            obs[r, col + d] = 1.0 if m[index[d]] else 0.0


@numba.njit(**_JIT)
def _place_row(dst, src, c, s, px, py, point_x, point_y, vec_x, vec_y, mask, turned):
    """dst = src with its points (columns point_x/point_y) rotated about (px, py), its planar
    vectors rotated, and every masked value zeroed; float32 arithmetic, as
    directive.transform_values does it. `turned` is scratch space; dst may be src."""
    n_p, n_v = point_x.shape[0], vec_x.shape[0]
    for j in range(n_p):
        x, y = src[point_x[j]] - px, src[point_y[j]] - py
        turned[2 * j], turned[2 * j + 1] = c * x - s * y + px, s * x + c * y + py
    for j in range(n_v):
        x, y = src[vec_x[j]], src[vec_y[j]]
        turned[2 * (n_p + j)], turned[2 * (n_p + j) + 1] = c * x - s * y, s * x + c * y
    for d in range(src.shape[0]):
        dst[d] = src[d] if mask[d] else 0.0
    for j in range(n_p + n_v):
        jx, jy = (point_x[j], point_y[j]) if j < n_p else (vec_x[j - n_p], vec_y[j - n_p])
        if mask[jx]:
            dst[jx] = turned[2 * j]
        if mask[jy]:
            dst[jy] = turned[2 * j + 1]


@numba.njit(**_JIT)
def place_directive(out, values, c, s, px, py, point_x, point_y, vec_x, vec_y, mask):
    """out (L, D) float32 = values (L, D) placed row by row (_place_row); `out` may be `values`."""
    turned = np.empty(2 * (point_x.shape[0] + vec_x.shape[0]), np.float32)
    for r in range(values.shape[0]):
        _place_row(out[r], values[r], c, s, px, py, point_x, point_y, vec_x, vec_y, mask, turned)


@numba.njit(**_JIT)
def place_rows(values, table, slots, placement, mask, written, upto, point_x, point_y, vec_x, vec_y):
    """Rows written[i] .. upto[i] of each humanoid i whose directive is bank entry table[slots[i]]
    placed by placement[i] = (cos, sin, pivot x, pivot y) under mask[i]; past the entry's end its
    last row is held (as env._directive_written holds it). Humanoids with slots[i] < 0 are skipped."""
    turned = np.empty(2 * (point_x.shape[0] + vec_x.shape[0]), np.float32)
    last = table.shape[1] - 1
    for i in range(values.shape[0]):
        k = slots[i]
        if k < 0:
            continue
        c, s, px, py = placement[i, 0], placement[i, 1], placement[i, 2], placement[i, 3]
        hi = min(upto[i], values.shape[1])
        for r in range(written[i], hi):
            _place_row(values[i, r], table[k, min(r, last)], c, s, px, py, point_x, point_y, vec_x, vec_y, mask[i],
                       turned)
        written[i] = max(written[i], hi)


@numba.njit(**_JIT)
def forward_kinematics_into(root_pos, local_rot, offsets, parents, pos, rot):
    """Global body positions pos (T, B, 3) and xyzw rotations rot (T, B, 4) of T frames from the
    root's positions (T, 3) and the local rotations (T, B, 4), bodies in tree order (parents[i] < i,
    -1 for the root); rotations.quat_mul and quat_rotate's operations in their order (the same
    numbers as motion.kinematics's numpy loop over bodies, which cost a third of an M+ segment)."""
    for t in range(local_rot.shape[0]):
        for i in range(local_rot.shape[1]):
            p = parents[i]
            if p < 0:
                for c in range(4):
                    rot[t, i, c] = local_rot[t, i, c]
                for c in range(3):
                    pos[t, i, c] = root_pos[t, c]
                continue
            ax, ay, az, aw = rot[t, p, 0], rot[t, p, 1], rot[t, p, 2], rot[t, p, 3]
            bx, by, bz, bw = local_rot[t, i, 0], local_rot[t, i, 1], local_rot[t, i, 2], local_rot[t, i, 3]
            rot[t, i, 0] = aw * bx + ax * bw + ay * bz - az * by
            rot[t, i, 1] = aw * by - ax * bz + ay * bw + az * bx
            rot[t, i, 2] = aw * bz + ax * by - ay * bx + az * bw
            rot[t, i, 3] = aw * bw - ax * bx - ay * by - az * bz
            vx, vy, vz = offsets[i, 0], offsets[i, 1], offsets[i, 2]
            tx, ty, tz = 2.0 * (ay * vz - az * vy), 2.0 * (az * vx - ax * vz), 2.0 * (ax * vy - ay * vx)
            pos[t, i, 0] = pos[t, p, 0] + (vx + aw * tx + (ay * tz - az * ty))
            pos[t, i, 1] = pos[t, p, 1] + (vy + aw * ty + (az * tx - ax * tz))
            pos[t, i, 2] = pos[t, p, 2] + (vz + aw * tz + (ax * ty - ay * tx))


@numba.njit(**_JIT)
def turn_qpos_into(out, qpos, c, s, ch, sh, px, py, tx, ty):
    """out (n, nq) = qpos with its root turned about the vertical through (px, py) by the yaw whose
    cosine and sine are c, s (ch, sh: of half of it), then moved by (tx, ty); as
    directive.transform_qpos's numpy version rounded it (a reset turned one row with ~20 calls)."""
    for i in range(qpos.shape[0]):
        for j in range(qpos.shape[1]):
            out[i, j] = qpos[i, j]
        x, y = qpos[i, 0] - px, qpos[i, 1] - py
        out[i, 0] = c * x - s * y + px + tx
        out[i, 1] = s * x + c * y + py + ty
        w, qx, qy, qz = qpos[i, 3], qpos[i, 4], qpos[i, 5], qpos[i, 6]
        out[i, 3], out[i, 4], out[i, 5], out[i, 6] = ch * w - sh * qz, ch * qx - sh * qy, ch * qy + sh * qx, ch * qz + sh * w


@numba.njit(**_JIT)
def turn_qvel_into(out, qvel, c, s):
    """out (n, nv) = qvel with its world-frame root velocity turned (c, s: the yaw's cosine, sine)."""
    for i in range(qvel.shape[0]):
        for j in range(qvel.shape[1]):
            out[i, j] = qvel[i, j]
        x, y = qvel[i, 0], qvel[i, 1]
        out[i, 0], out[i, 1] = c * x - s * y, s * x + c * y


@numba.njit(**_JIT)
def _rot6d_column(r6, a, b, c):
    """Gram-Schmidt of a 6D rotation (two columns) into its three columns a, b, c (written in place)."""
    na = np.sqrt(r6[0] * r6[0] + r6[1] * r6[1] + r6[2] * r6[2])
    na = max(na, 1e-8)
    for d in range(3):
        a[d] = r6[d] / na
    dot = a[0] * r6[3] + a[1] * r6[4] + a[2] * r6[5]
    for d in range(3):
        b[d] = r6[3 + d] - dot * a[d]
    nb = max(np.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]), 1e-8)
    for d in range(3):
        b[d] /= nb
    c[0] = a[1] * b[2] - a[2] * b[1]
    c[1] = a[2] * b[0] - a[0] * b[2]
    c[2] = a[0] * b[1] - a[1] * b[0]


@numba.njit(**_JIT)
def tracking_errors_into(err, given, body_pos, body_mat, qpos, qvel, hc, hs, ref, mask, sl):
    """err, given (n, 8): each tracking term's squared error and whether the directive gives it,
    in rewards.CASCADE order (height, facing, root velocity, root angular velocity, root xy, hinge
    angles, q^l, q^g). sl: the start of each directive field (rewards._KERNEL_FIELDS order)."""
    root_xy, root_z, root_rot, root_linvel, root_angvel, dof, local_pos, global_pos = (
        sl[0], sl[1], sl[2], sl[3], sl[4], sl[5], sl[6], sl[7])
    n, nb, ndof = body_pos.shape[0], body_pos.shape[1], qpos.shape[1] - 7
    two_pi = 2.0 * np.pi
    a, b, cc = np.empty(3), np.empty(3), np.empty(3)
    r6 = np.empty(6)
    for i in range(n):
        m, r = mask[i], ref[i]
        # height
        e = body_pos[i, 0, 2] - r[root_z]
        err[i, 0] = e * e if m[root_z] else 0.0
        given[i, 0] = m[root_z]
        # facing: the angle between the root's orientation and the directive's
        ok = True
        for d in range(6):
            r6[d] = r[root_rot + d]
            ok = ok and m[root_rot + d]
        _rot6d_column(r6, a, b, cc)
        tr = 0.0
        for row in range(3):
            tr += body_mat[i, 0, row, 0] * a[row] + body_mat[i, 0, row, 1] * b[row] + body_mat[i, 0, row, 2] * cc[row]
        cos = min(max((tr - 1.0) / 2.0, -1.0), 1.0)
        angle = np.arccos(cos)
        err[i, 1] = angle * angle
        given[i, 1] = ok
        # root linear velocity (world frame) and angular velocity (MuJoCo's is body-frame: turned to world)
        sv, sw, nv, nw = 0.0, 0.0, 0, 0
        for d in range(3):
            if m[root_linvel + d]:
                e = qvel[i, d] - r[root_linvel + d]
                sv += e * e
                nv += 1
            if m[root_angvel + d]:
                w = body_mat[i, 0, d, 0] * qvel[i, 3] + body_mat[i, 0, d, 1] * qvel[i, 4] + body_mat[i, 0, d, 2] * qvel[i, 5]
                e = w - r[root_angvel + d]
                sw += e * e
                nw += 1
        err[i, 2], given[i, 2] = sv, nv > 0
        err[i, 3], given[i, 3] = sw, nw > 0
        # root xy
        sxy, nxy = 0.0, 0
        for d in range(2):
            if m[root_xy + d]:
                e = body_pos[i, 0, d] - r[root_xy + d]
                sxy += e * e
                nxy += 1
        err[i, 4], given[i, 4] = sxy, nxy > 0
        # hinge angles, wrapped (only the square is used, so the edge at pi is moot)
        sd, nd = 0.0, 0
        for d in range(ndof):
            if m[dof + d]:
                e = qpos[i, 7 + d] - r[dof + d]
                e -= two_pi * np.rint(e / two_pi)
                sd += e * e
                nd += 1
        err[i, 5], given[i, 5] = sd / max(nd, 1), nd > 0
        # body positions: root-relative in the heading frame (q^l), and global (q^g); a body is
        # given when all three of its numbers are
        c, s = hc[i], hs[i]
        sl_, nl, sg, ng = 0.0, 0, 0.0, 0
        for bb in range(nb):
            jl, jg = local_pos + 3 * bb, global_pos + 3 * bb
            if m[jl] and m[jl + 1] and m[jl + 2]:
                x, y = _turn(body_pos[i, bb, 0] - body_pos[i, 0, 0], body_pos[i, bb, 1] - body_pos[i, 0, 1], c, s)
                z = body_pos[i, bb, 2] - body_pos[i, 0, 2]
                sl_ += (x - r[jl]) ** 2 + (y - r[jl + 1]) ** 2 + (z - r[jl + 2]) ** 2
                nl += 1
            if m[jg] and m[jg + 1] and m[jg + 2]:
                sg += ((body_pos[i, bb, 0] - r[jg]) ** 2 + (body_pos[i, bb, 1] - r[jg + 1]) ** 2
                       + (body_pos[i, bb, 2] - r[jg + 2]) ** 2)
                ng += 1
        err[i, 6], given[i, 6] = sl_ / max(nl, 1), nl > 0
        err[i, 7], given[i, 7] = sg / max(ng, 1), ng > 0


@numba.njit(**_JIT)
def drifted_into(out, body_pos, ref, mask, path_xy, sl, max_body, max_root, max_path):
    """out (n,) bool: whether each humanoid is further from its directive than allowed: the mean
    distance of the given global body positions (a body is given when all three numbers are) over
    max_body; else, when the root's xy is given, its distance over max_root; else, for a
    velocity-only directive and max_path >= 0, the distance from where its velocities lead
    (path_xy) over max_path. sl: the starts of root_xy, root_linvel and global_pos."""
    root_xy, root_linvel, global_pos = sl[0], sl[1], sl[2]
    n, nb = body_pos.shape[0], body_pos.shape[1]
    for i in range(n):
        m, r = mask[i], ref[i]
        total, given = 0.0, 0
        for b in range(nb):
            j = global_pos + 3 * b
            if m[j] and m[j + 1] and m[j + 2]:
                total += np.sqrt((body_pos[i, b, 0] - r[j]) ** 2 + (body_pos[i, b, 1] - r[j + 1]) ** 2
                                 + (body_pos[i, b, 2] - r[j + 2]) ** 2)
                given += 1
        if given > 0:
            out[i] = total / given > max_body
        elif m[root_xy] and m[root_xy + 1]:
            out[i] = np.sqrt((body_pos[i, 0, 0] - r[root_xy]) ** 2 + (body_pos[i, 0, 1] - r[root_xy + 1]) ** 2) > max_root
        elif max_path >= 0 and m[root_linvel] and m[root_linvel + 1]:
            out[i] = np.sqrt((body_pos[i, 0, 0] - path_xy[i, 0]) ** 2 + (body_pos[i, 0, 1] - path_xy[i, 1]) ** 2) > max_path
        else:
            out[i] = False


@numba.njit(**_JIT)
def kinematics_into(mj_kinematics, model, data, qpos, d_qpos, d_xpos, d_xquat, d_xmat, pos, quat, mat):
    """MuJoCo's own kinematics pass for each row of qpos (n, nq), in one compiled loop: the
    positions (n, B, 3), xyzw orientations (n, B, 4; MuJoCo's are wxyz) and rotation matrices
    (n, B, 9) of bodies 1..B. mj_kinematics: a ctypes function of (model address, data address);
    d_*: that MjData's qpos, xpos, xquat and xmat arrays."""
    for k in range(qpos.shape[0]):
        for j in range(qpos.shape[1]):
            d_qpos[j] = qpos[k, j]
        mj_kinematics(model, data)
        for b in range(pos.shape[1]):
            for c in range(3):
                pos[k, b, c] = d_xpos[b + 1, c]
            for c in range(3):
                quat[k, b, c] = d_xquat[b + 1, c + 1]
            quat[k, b, 3] = d_xquat[b + 1, 0]
            for c in range(9):
                mat[k, b, c] = d_xmat[b + 1, c]


@numba.njit(**_JIT)
def finish_step(out_state, out_sensors, state, sensors, qvel_start, qvel_stop, max_qvel, min_advance, bad):
    """After a rollout of n simulations: state[i] and sensors[i] become the last substep's rows of
    out_state and out_sensors (n, substeps, ...), and bad[i] whether simulation i diverged: a
    non-finite number, a velocity beyond max_qvel, or simulation time (state column 0) that moved
    less than min_advance (MuJoCo resets a diverging simulation itself)."""
    last = out_state.shape[1] - 1
    for i in range(state.shape[0]):
        t_before = state[i, 0]
        b = False
        for j in range(state.shape[1]):
            x = out_state[i, last, j]
            state[i, j] = x
            if not np.isfinite(x) or (qvel_start <= j < qvel_stop and abs(x) > max_qvel):
                b = True
        for j in range(sensors.shape[1]):
            sensors[i, j] = out_sensors[i, last, j]
        bad[i] = b or state[i, 0] < t_before + min_advance
