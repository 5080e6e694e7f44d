# SPDX-License-Identifier: MIT
"""The one parser of the saved-agent format the tests forge files with (format version
9: cpp/xcsrr/serialize.cpp): the offset of every field, and the helpers to change a field
and seal the file with a fresh CRC-32. Used by test_hardening.py and by the child process
of test_fuzz.py."""
import struct
import zlib

#: The per-slot classifier values, one f64 per slot each, in file order.
SLOT_VALUES = ("pred", "err", "fit", "exp", "ts", "as")


class SavedFile:
    """Offsets of the fields of a saved agent, parsed from its bytes; ``data`` is a
    mutable copy that ``put`` and ``seal`` work on."""

    def __init__(self, data):
        self.data = bytearray(data)
        p = 20
        self.params = []  # offsets of the parameter values
        self.param_at = {}  # parameter name -> offset of its value
        (n_params,) = struct.unpack_from("<I", data, p)
        self.n_params = p
        p += 4
        values = {}
        for _ in range(n_params):
            (k,) = struct.unpack_from("<I", data, p)
            name = data[p + 4:p + 4 + k].decode()
            self.params.append(p + 4 + k)
            self.param_at[name] = p + 4 + k
            values[name] = struct.unpack_from("<d", data, p + 4 + k)[0]
            p += 4 + k + 8
        self.dims = p
        self.d, self.na = struct.unpack_from("<II", data, p)
        p += 8
        self.bounds = p
        p += 16 * (self.d + self.na)
        self.counters = p  # seed, t, last_ga
        p += 24
        self.payoff = p  # u8 whether a payoff was credited, f64 lowest, f64 highest
        p += 17
        self.rng = p
        p += 64
        (self.cap,) = struct.unpack_from("<I", data, p)
        self.cap_at = p
        p += 4
        self.genes = p
        p += 8 * self.cap * (2 * self.d + self.na)
        self.cls = p  # the SLOT_VALUES: cap doubles each
        self.field = {k: p + 8 * self.cap * i for i, k in enumerate(SLOT_VALUES)}
        p += 8 * self.cap * len(SLOT_VALUES)
        self.num = p
        p += 4 * self.cap
        self.alive = p
        p += self.cap
        self.gen = p
        p += 4 * self.cap
        self.nfree_at = p
        (self.nfree,) = struct.unpack_from("<I", data, p)
        self.free = p + 4
        p += 4 + 4 * self.nfree
        self.sets = []  # offsets of the counts of the slot lists
        self.has = [p]
        p += 1 + 8
        self.sets.append(p)
        p += 4 + 8 * struct.unpack_from("<I", data, p)[0]
        self.has.append(p)
        p += 1
        self.sets.append(p)
        p += 4 + 8 * struct.unpack_from("<I", data, p)[0]
        self.pending = p
        p += 8 * (2 * self.na + 2 * self.d)
        self.slopes = p
        p += 8 * self.cap * self.na * self.d
        self.pred_slopes = p  # then the offsets of the linear predictions
        p += 8 * self.cap * (self.d + 1)
        self.best = p  # the best-action shares
        p += 8 * self.cap
        for _ in range(2):
            self.sets.append(p)
            p += 4 + 8 * struct.unpack_from("<I", data, p)[0]
        # Pending n-step credit: count, then per set two slot lists, the applied action,
        # the input, the reward sum (f64) and count (i32).
        self.window_at = p
        (nwin,) = struct.unpack_from("<I", data, p)
        self.nwin = nwin
        p += 4
        self.window_values = []
        for _ in range(nwin):
            for _ in range(2):
                self.sets.append(p)
                p += 4 + 8 * struct.unpack_from("<I", data, p)[0]
            self.window_values += [p + 8 * j for j in range(self.na + self.d + 1)]
            p += 8 * (self.na + self.d + 1)
            self.window_values.append(-p)  # the count (i32), marked negative
            p += 4
        # noise_share < 1: a noisy-step flag (u8) for the previous, the current and each
        # pending set.
        self.flags = p if values["noise_share"] < 1.0 else None
        if self.flags is not None:
            p += 2 + nwin
        # explore_ipw > 0: an error weight (f64) for the previous, the current and each
        # pending set.
        self.weights = p if values.get("explore_ipw", 0.0) > 0.0 else None
        if self.weights is not None:
            p += 8 * (2 + nwin)
        # advantage > 0: an action gap (f64) for the previous, the current and each pending
        # set.
        self.gaps = p if values.get("advantage", 0.0) > 0.0 else None
        if self.gaps is not None:
            p += 8 * (2 + nwin)
        # Decisions awaiting counterfactual credit: count, then per decision K (i32), the
        # chosen cluster (i32), whether its actions are computed (u8), the input, K
        # actions, probes and noise, K slot lists, [M].
        (nhs,) = struct.unpack_from("<I", data, p)
        self.has_at = p
        p += 4
        for _ in range(nhs):
            (k,) = struct.unpack_from("<i", data, p)
            p += 9 + 8 * (self.d + 3 * k * self.na)
            for _ in range(k + 1):
                self.sets.append(p)
                p += 4 + 8 * struct.unpack_from("<I", data, p)[0]
        # The optional last sections, each after a tag (u8): the recursive least-squares
        # gains (1: cap (d + 1)^2 f64), the local credit's payoff models (2: cap ((na + 1)
        # (d + 1) + 3) f64), the self-adaptive mutation steps (3: cap f64).
        self.gains = self.payoff_models = self.mutation_steps = None
        if p < len(data) - 4 and data[p] == 1:
            self.gains = p + 1
            p += 1 + 8 * self.cap * (self.d + 1) ** 2
        if p < len(data) - 4 and data[p] == 2:
            self.payoff_models = p + 1
            p += 1 + 8 * self.cap * ((self.na + 1) * (self.d + 1) + 3)
        if p < len(data) - 4 and data[p] == 3:
            self.mutation_steps = p + 1
            p += 1 + 8 * self.cap
        assert p == len(data) - 4, (p, len(data))

    def alive_slots(self):
        return [s for s in range(self.cap) if self.data[self.alive + s]]

    def free_slots(self):
        return [s for s in range(self.cap) if not self.data[self.alive + s]]

    def put(self, field, slot, value):
        """Set one slot's classifier value (a name of SLOT_VALUES)."""
        struct.pack_into("<d", self.data, self.field[field] + 8 * slot, value)

    def seal(self) -> bytes:
        """The file with its CRC-32 recomputed over the payload."""
        return seal(self.data)

    def without_param(self, name) -> bytes:
        """The file as a version without parameter ``name`` wrote it: its entry (name and
        value) taken out, the count and the payload size in the header one entry less,
        sealed."""
        end = self.param_at[name] + 8
        start = end - 8 - len(name) - 4
        body = self.data[:start] + self.data[end:]
        struct.pack_into("<I", body, 20, len(self.param_at) - 1)
        struct.pack_into("<Q", body, 12, len(body) - 24)
        return seal(body)


def seal(data) -> bytes:
    """Header and payload of ``data`` with the CRC-32 of the payload after them (the
    last four bytes of ``data`` are replaced)."""
    payload = bytes(data[20:-4])
    return bytes(data[:-4]) + struct.pack("<I", zlib.crc32(payload))
