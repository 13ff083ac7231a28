/// @file sim_state.h
/// The saved state of a run (`sidcar run --save-state / --initial-state`,
/// docs/run.md): every ODE body's position, quaternion, linear and angular
/// velocity as exact doubles, the input vector, the settle's facts, and
/// each kind's own run state through its `save` / `load` hooks
/// (sidcar/sim_kind.h). A run started from a saved state continues exactly
/// as the run that saved it: the same bytes in every output.
///
/// The file: the magic "SIDCARST", the format version, then what the
/// state was made from (the sidcar version, a hash of the model file's
/// bytes, the overrides, the options that change the state), then the
/// state, and a 64-bit FNV-1a checksum of all before it. A load refuses a
/// state made from anything else, and a file that is truncated or corrupt.
/// Doubles are stored in the machine's byte order.
#ifndef SIDCAR_SIM_STATE_H
#define SIDCAR_SIM_STATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sidcar/error.h"
#include "sidcar/sid.h"
#include "sidcar/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What a kind's `save` hook writes into (sim_kind.h).
typedef struct scStateWriter scStateWriter;
/// What a kind's `load` hook reads from: its own bytes, and no more.
typedef struct scStateReader scStateReader;

/// Appends n bytes (out of memory is remembered and reported by the save).
void sc_state_put(scStateWriter *w, const void *p, size_t n);
/// Reads the next n bytes into p; false (p zeroed) past the kind's bytes.
bool sc_state_get(scStateReader *r, void *p, size_t n);

/// One variable or struct member, by its size.
#define SC_STATE_PUT(w, x) sc_state_put((w), &(x), sizeof(x))
#define SC_STATE_GET(r, x) sc_state_get((r), &(x), sizeof(x))

/// A SID channel's state, member by member (no padding bytes in the file:
/// the file is byte-identical between runs).
void sc_state_put_sid(scStateWriter *w, const scSidState *st);
bool sc_state_get_sid(scStateReader *r, scSidState *st);

/// What a state is made from and checked against.
typedef struct scSimStateKey {
  const char *tool_version; ///< e.g. "0.1.0"
  const char *model_hash;   ///< the model file's sc_file_hash
                            ///< (sidcar/file_hash.h), 16 hex digits
  const char *model_path;   ///< for messages
  const char *overrides;    ///< the overrides as "NAME=VALUE\n" lines, in
                            ///< the order given ("" none)
} scSimStateKey;

/// Writes the state of `s` now (its settle's facts: `settled` tells
/// whether it settled) to `path`, whole or not at all (a temporary file
/// renamed into place). `option` names the option in messages.
bool sc_sim_state_write(const scSim *s, const scSimStateKey *key, bool settled,
                       const char *path, const char *option, scError *err);

/// Sets `s` (freshly built from the same model and options, its inputs at
/// their t = 0 values) to the state in `path`. False with "option
/// --<option>: FILE: what differs or is wrong" in err; `s` is then to be
/// destroyed. *settled: whether the saved run had settled.
bool sc_sim_state_read(scSim *s, const scSimStateKey *key, const char *path,
                       const char *option, bool *settled, scError *err);

#ifdef __cplusplus
}
#endif

#endif
