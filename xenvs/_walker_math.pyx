# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""The per-step arithmetic of the PyBullet locomotors, in C.

Same operations, in the same order and precision, as the reference (see ``walker_base``):
joint values rounded to float32, the body position averaged over the parts, the
observation computed in double precision then stored as float32 and clipped to ±5. Moving
it out of Python halves the cost of a step beyond the physics.
"""

cimport numpy as cnp
from libc.math cimport asin, atan2, cos, fabs, sin, sqrt

import numpy as np

cnp.import_array()

cdef double PI_2 = 1.5707963267948966


cdef class WalkerMath:
    """Holds the robot's constants and the values of the last observation."""

    cdef int njoints, nfeet, nobs, nparts
    cdef double[::1] mid, half
    cdef float[::1] jpos, jspeed
    cdef readonly int joints_at_limit
    cdef readonly double body_x, body_y, target_dist, angle_to_target, pitch, z
    cdef readonly bint finite
    cdef double target_x, target_y, clip

    def __init__(self, mid, half, int nfeet, int nparts, double target_x, double target_y,
                 double clip):
        self.mid = np.ascontiguousarray(mid, dtype=np.float64)
        self.half = np.ascontiguousarray(half, dtype=np.float64)
        self.njoints = self.mid.shape[0]
        self.nfeet = nfeet
        self.nobs = 8 + 2 * self.njoints + nfeet
        self.nparts = nparts
        self.jpos = np.zeros(self.njoints, dtype=np.float32)
        self.jspeed = np.zeros(self.njoints, dtype=np.float32)
        self.target_x, self.target_y, self.clip = target_x, target_y, clip

    @property
    def joint_positions(self):
        """Scaled joint positions (float32 values) of the last observation."""
        return np.asarray(self.jpos).tolist()

    @property
    def joint_speeds(self):
        return np.asarray(self.jspeed).tolist()

    def observe(self, states, links, base_pos, torso_pos, torso_orn, speed, feet_contact,
                bint include_floor, double initial_z):
        """The observation (float32 ndarray) from pybullet's query results.

        ``states``: getJointStates; ``links``: getLinkStates of the parts; ``base_pos``: the
        base position when the base is a part, else None; ``torso_*``, ``speed``: the
        torso's position, orientation (x, y, z, w) and world linear velocity.
        """
        cdef int i, n = self.njoints, limit = 0
        cdef double p, v, sx = 0.0, sy = 0.0, x, y, zq, w, roll, pitch, yaw, sinp, dx, dy
        cdef double cy, sy_, hi = self.clip, lo = -self.clip, val
        cdef float f
        for i in range(n):
            st = states[i]
            p = st[0]
            v = st[1]
            f = <float>((p - self.mid[i]) / self.half[i])
            self.jpos[i] = f
            if f > 0.99 or f < -0.99:
                limit += 1
            self.jspeed[i] = <float>(0.1 * v)
        self.joints_at_limit = limit
        for link in links:
            pos = link[0]
            sx += <double>pos[0]
            sy += <double>pos[1]
        cdef int nparts = self.nparts
        if base_pos is not None:
            sx += <double>base_pos[0]
            sy += <double>base_pos[1]
        if include_floor:
            nparts += 1  # the floor sits at the origin: it adds to the count only
        self.body_x = sx / nparts
        self.body_y = sy / nparts
        self.z = torso_pos[2]
        x, y, zq, w = torso_orn[0], torso_orn[1], torso_orn[2], torso_orn[3]
        sinp = -2.0 * (x * zq - w * y)
        if sinp >= 1.0:
            pitch = PI_2
        elif sinp <= -1.0:
            pitch = -PI_2
        else:
            pitch = asin(sinp)
        roll = atan2(2.0 * (y * zq + w * x), w * w - x * x - y * y + zq * zq)
        yaw = atan2(2.0 * (x * y + w * zq), w * w + x * x - y * y - zq * zq)
        self.pitch = pitch
        dy = self.target_y - self.body_y
        dx = self.target_x - self.body_x
        self.target_dist = sqrt(dy * dy + dx * dx)
        self.angle_to_target = atan2(dy, dx) - yaw
        cy = cos(-yaw)
        sy_ = sin(-yaw)
        cdef double s0 = speed[0], s1 = speed[1], s2 = speed[2]
        cdef cnp.npy_intp dims = self.nobs
        cdef cnp.ndarray arr = cnp.PyArray_EMPTY(1, &dims, cnp.NPY_FLOAT32, 0)
        cdef float *obs = <float *>cnp.PyArray_DATA(arr)
        obs[0] = <float>(self.z - initial_z)
        obs[1] = <float>sin(self.angle_to_target)
        obs[2] = <float>cos(self.angle_to_target)
        obs[3] = <float>(0.3 * (cy * s0 - sy_ * s1))
        obs[4] = <float>(0.3 * (sy_ * s0 + cy * s1))
        obs[5] = <float>(0.3 * s2)
        obs[6] = <float>roll
        obs[7] = <float>pitch
        for i in range(n):
            obs[8 + 2 * i] = self.jpos[i]
            obs[9 + 2 * i] = self.jspeed[i]
        for i in range(self.nfeet):
            obs[8 + 2 * n + i] = <float>(<double>feet_contact[i])
        self.finite = True
        for i in range(self.nobs):
            val = obs[i]
            if val != val:  # NaN ends the episode; infinities are clipped, as in the reference
                self.finite = False
            elif val > hi:
                obs[i] = <float>hi
            elif val < lo:
                obs[i] = <float>lo
        return arr

    def electricity(self, action, double electricity_cost, double stall_cost):
        """``electricity_cost·mean(|a·speed|) + stall_cost·mean(a²)`` (a unclipped)."""
        cdef int i, n = self.njoints
        cdef double a, s_abs = 0.0, s_sq = 0.0
        for i in range(n):
            a = action[i]
            s_abs += fabs(a * <double>self.jspeed[i])
            s_sq += a * a
        return electricity_cost * s_abs / n + stall_cost * s_sq / n
