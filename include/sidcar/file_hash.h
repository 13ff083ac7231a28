/// @file file_hash.h
/// A content hash of a file (FNV-1a, 64 bits, as 16 hex digits): which
/// model or scenario a result came from (summary.json, sweep resume).
#ifndef SIDCAR_FILE_HASH_H
#define SIDCAR_FILE_HASH_H

#ifdef __cplusplus
extern "C" {
#endif

/// The hash of the bytes of `path` into out ("" if it cannot be read).
void sc_file_hash(const char *path, char out[17]);

#ifdef __cplusplus
}
#endif

#endif
