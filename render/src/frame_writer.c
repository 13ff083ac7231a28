// The frame writer: a bounded queue of frames, one worker thread that
// PNG-encodes each into DIR/frame_NNNNNN.png and/or writes it raw to an
// ffmpeg pipe. One thread pushes; frames are written in push order, and a
// frame's bytes do not depend on timing.
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render_internal.h"

extern char **environ;

enum { kMaxQueue = 64 };

struct scFrameWriter {
  scFrameWriterDef def;
  char *dir;          // frames_dir, copied (NULL: no PNGs)
  size_t frame_bytes; // width * height * 3
  // A slot's rows are the PNG's: a 0 byte ("no filter") before each, so
  // that the PNG compresses them where they lie (0.27 ms a 1280 x 720
  // frame of copying saved); slot[i] is the first pixel, of slot_mem[i].
  size_t stride;      // width * 3 + 1
  unsigned char *slot_mem[kMaxQueue], *slot[kMaxQueue];
  unsigned char *packed; // a frame's rows end to end, for ffmpeg
  long slot_index[kMaxQueue]; // frame number of each queued frame
  int nslot, head, queued;    // ring: head is the oldest queued frame
  long pushed;
  pthread_mutex_t mu;
  pthread_cond_t not_empty, not_full;
  bool closing, failed;
  scError err; // the first failure (under mu)
  pthread_t worker;
  bool worker_started;
  scPngScratch png;  // the worker's
  pid_t ffmpeg_pid; // 0: none
  int ffmpeg_fd;    // write end of its stdin; -1: none
};

scFrameWriterDef sc_frame_writer_default_def(int width, int height) {
  scFrameWriterDef d;
  memset(&d, 0, sizeof d);
  d.width = width;
  d.height = height;
  d.ffmpeg = "ffmpeg";
  d.fps = 30.0;
  d.queue_frames = 4;
  d.first_index = 0;
  d.png = sc_png_default_settings();
  return d;
}

long sc_frame_writer_count(const scFrameWriter *w) { return w->pushed; }

static void fail(scFrameWriter *w, const scError *e) {
  pthread_mutex_lock(&w->mu);
  if (!w->failed) {
    w->failed = true;
    w->err = *e;
  }
  pthread_mutex_unlock(&w->mu);
}

static bool write_all(int fd, const unsigned char *p, size_t n) {
  while (n > 0) {
    ssize_t k = write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR)
        continue;
      return false;
    }
    p += k;
    n -= (size_t)k;
  }
  return true;
}

// n rows of `bytes` each from src (rows sstride apart) to dst (dstride).
static void copy_rows(unsigned char *dst, size_t dstride,
                      const unsigned char *src, size_t sstride, int n,
                      size_t bytes) {
  for (int y = 0; y < n; ++y)
    memcpy(dst + y * dstride, src + y * sstride, bytes);
}

static void *worker_main(void *arg) {
  scFrameWriter *w = arg;
  for (;;) {
    pthread_mutex_lock(&w->mu);
    while (w->queued == 0 && !w->closing)
      pthread_cond_wait(&w->not_empty, &w->mu);
    if (w->queued == 0 && w->closing) {
      pthread_mutex_unlock(&w->mu);
      break;
    }
    int at = w->head;
    bool failed = w->failed;
    pthread_mutex_unlock(&w->mu);

    // After a failure frames are only drained, so that push never waits
    // for ever; it reports the failure instead.
    if (!failed) {
      scError e = {{0}};
      const unsigned char *rgb = w->slot[at];
      if (w->dir) {
        char path[4200];
        snprintf(path, sizeof path, "%s/frame_%06ld.png", w->dir,
                 w->slot_index[at]);
        if (!sc_png_write_with(path, rgb, w->def.width, w->def.height,
                               w->stride, true, &w->def.png, &w->png, &e))
          fail(w, &e);
      }
      if (w->ffmpeg_fd >= 0) {
        size_t row = (size_t)w->def.width * 3; // ffmpeg's rows: packed
        copy_rows(w->packed, row, rgb, w->stride, w->def.height, row);
        if (!write_all(w->ffmpeg_fd, w->packed, w->frame_bytes)) {
          sc_error_set(&e,
                       "video: ffmpeg stopped reading frames at frame %ld "
                       "(%s; its own message, if any, is above)",
                       w->slot_index[at], strerror(errno));
          fail(w, &e);
        }
      }
    }
    pthread_mutex_lock(&w->mu);
    w->head = (w->head + 1) % w->nslot;
    w->queued--;
    pthread_cond_signal(&w->not_full);
    pthread_mutex_unlock(&w->mu);
  }
  return NULL;
}

// The ffmpeg program: `name` if it has a slash, else the first executable
// `name` on PATH. NULL when there is none.
static char *find_program(const char *name) {
  if (strchr(name, '/')) {
    if (access(name, X_OK) != 0)
      return NULL;
    char *p = malloc(strlen(name) + 1);
    if (p)
      strcpy(p, name);
    return p;
  }
  const char *path = getenv("PATH");
  if (!path || !*path)
    path = "/usr/local/bin:/usr/bin:/bin";
  size_t nlen = strlen(name);
  for (const char *dir = path;;) {
    const char *end = strchr(dir, ':');
    size_t dlen = end ? (size_t)(end - dir) : strlen(dir);
    char *cand = malloc(dlen + nlen + 3);
    if (!cand)
      return NULL;
    snprintf(cand, dlen + nlen + 3, "%.*s/%s", (int)dlen, dlen ? dir : ".",
             name);
    struct stat st;
    if (stat(cand, &st) == 0 && S_ISREG(st.st_mode) && access(cand, X_OK) == 0)
      return cand;
    free(cand);
    if (!end)
      return NULL;
    dir = end + 1;
  }
}

static bool start_ffmpeg(scFrameWriter *w, scError *err) {
  const scFrameWriterDef *d = &w->def;
  const char *name = d->ffmpeg ? d->ffmpeg : "ffmpeg";
  char *exe = find_program(name);
  if (!exe) {
    if (strchr(name, '/'))
      sc_error_set(err,
                   "video: ffmpeg '%s' is not an executable file; "
                   "install ffmpeg (Debian: apt-get install ffmpeg) or "
                   "leave out the video",
                   name);
    else
      sc_error_set(err,
                   "video: ffmpeg is not installed (no '%s' on PATH); "
                   "install it (Debian: apt-get install ffmpeg) or "
                   "leave out the video (PNG frames need no ffmpeg)",
                   name);
    return false;
  }
  char size[32], rate[32];
  snprintf(size, sizeof size, "%dx%d", d->width, d->height);
  snprintf(rate, sizeof rate, "%.17g", d->fps);
  const char *ext = strrchr(d->video_path, '.');
  bool yuv =
      ext && (strcasecmp(ext, ".mp4") == 0 || strcasecmp(ext, ".mov") == 0 ||
              strcasecmp(ext, ".m4v") == 0 || strcasecmp(ext, ".mkv") == 0);
  // yuv420p plays everywhere but needs even sizes: pad by a pixel.
  const char *argv[32];
  int n = 0;
  argv[n++] = exe;
  argv[n++] = "-hide_banner";
  argv[n++] = "-loglevel";
  argv[n++] = "error";
  argv[n++] = "-y";
  argv[n++] = "-f";
  argv[n++] = "rawvideo";
  argv[n++] = "-pix_fmt";
  argv[n++] = "rgb24";
  argv[n++] = "-video_size";
  argv[n++] = size;
  argv[n++] = "-framerate";
  argv[n++] = rate;
  argv[n++] = "-i";
  argv[n++] = "-";
  argv[n++] = "-an";
  if (yuv) {
    argv[n++] = "-vf";
    argv[n++] = "pad=ceil(iw/2)*2:ceil(ih/2)*2";
    argv[n++] = "-pix_fmt";
    argv[n++] = "yuv420p";
  }
  argv[n++] = d->video_path;
  argv[n] = NULL;

  int fds[2];
  if (pipe(fds) != 0) {
    sc_error_set(err, "video: cannot make a pipe: %s", strerror(errno));
    free(exe);
    return false;
  }
  fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  pid_t pid = 0;
  int rc = posix_spawn(&pid, exe, &fa, NULL, (char *const *)argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[0]);
  if (rc != 0) {
    sc_error_set(err, "video: cannot start '%s': %s", exe, strerror(rc));
    close(fds[1]);
    free(exe);
    return false;
  }
  free(exe);
  w->ffmpeg_pid = pid;
  w->ffmpeg_fd = fds[1];
  return true;
}

// Closes ffmpeg's input and waits for it; false (in err) if it failed.
static bool stop_ffmpeg(scFrameWriter *w, scError *err) {
  if (w->ffmpeg_fd >= 0)
    close(w->ffmpeg_fd);
  w->ffmpeg_fd = -1;
  if (w->ffmpeg_pid <= 0)
    return true;
  int status = 0;
  pid_t got;
  do {
    got = waitpid(w->ffmpeg_pid, &status, 0);
  } while (got < 0 && errno == EINTR);
  w->ffmpeg_pid = 0;
  if (got < 0) {
    sc_error_set(err, "video: cannot wait for ffmpeg: %s", strerror(errno));
    return false;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return true;
  if (WIFEXITED(status))
    sc_error_set(err, "video: ffmpeg failed (exit status %d) writing '%s'",
                 WEXITSTATUS(status), w->def.video_path);
  else
    sc_error_set(err, "video: ffmpeg was killed by signal %d writing '%s'",
                 WTERMSIG(status), w->def.video_path);
  return false;
}

static void destroy(scFrameWriter *w) {
  for (int i = 0; i < w->nslot; ++i)
    free(w->slot_mem[i]);
  free(w->packed);
  sc_png_scratch_free(&w->png);
  free(w->dir);
  pthread_mutex_destroy(&w->mu);
  pthread_cond_destroy(&w->not_empty);
  pthread_cond_destroy(&w->not_full);
  free(w);
}

scFrameWriter *sc_frame_writer_create(const scFrameWriterDef *def,
                                      scError *err) {
  if (def->width < 1 || def->height < 1 || def->width > 65535 ||
      def->height > 65535) {
    sc_error_set(err, "frames: bad frame size %d x %d", def->width,
                 def->height);
    return NULL;
  }
  if (def->queue_frames < 1 || def->queue_frames > kMaxQueue) {
    sc_error_set(err, "frames: queue of %d frames is out of range (1 to %d)",
                 def->queue_frames, kMaxQueue);
    return NULL;
  }
  if (def->first_index < 0) {
    sc_error_set(err, "frames: first index %d is negative", def->first_index);
    return NULL;
  }
  if (def->video_path && !(def->fps > 0.0 && def->fps <= 1000.0)) {
    sc_error_set(err,
                 "video: frame rate %g is out of range (0 to 1000 "
                 "frames/s)",
                 def->fps);
    return NULL;
  }
  if (!def->frames_dir && !def->video_path) {
    sc_error_set(err, "frames: neither a frame directory nor a video file "
                      "was given");
    return NULL;
  }
  char why[160];
  if (!sc_png_check_settings(&def->png, why, sizeof why)) {
    sc_error_set(err, "frames: bad PNG settings (%s)", why);
    return NULL;
  }
  scFrameWriter *w = calloc(1, sizeof *w);
  if (!w) {
    sc_error_set(err, "frames: out of memory");
    return NULL;
  }
  w->def = *def;
  w->ffmpeg_fd = -1;
  w->frame_bytes = (size_t)def->width * def->height * 3;
  w->stride = (size_t)def->width * 3 + 1;
  pthread_mutex_init(&w->mu, NULL);
  pthread_cond_init(&w->not_empty, NULL);
  pthread_cond_init(&w->not_full, NULL);
  w->nslot = def->queue_frames;
  for (int i = 0; i < w->nslot; ++i) {
    // (calloc: the filter bytes 0, and the renderer never writes them)
    w->slot_mem[i] = calloc((size_t)def->height, w->stride);
    w->slot[i] = w->slot_mem[i] ? w->slot_mem[i] + 1 : NULL;
    if (!w->slot[i]) {
      sc_error_set(err, "frames: out of memory for %d frames of %d x %d",
                   w->nslot, def->width, def->height);
      destroy(w);
      return NULL;
    }
  }
  if (def->frames_dir) {
    const char *dir = def->frames_dir;
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
      --len;
    w->dir = malloc(len + 1);
    if (!w->dir || len == 0 || len > 4000) {
      sc_error_set(err, "frames: bad directory name '%s'", dir);
      destroy(w);
      return NULL;
    }
    memcpy(w->dir, dir, len);
    w->dir[len] = 0;
    struct stat st;
    if (mkdir(w->dir, 0777) != 0 && errno != EEXIST) {
      sc_error_set(err, "frames: cannot make directory '%s': %s", w->dir,
                   strerror(errno));
      destroy(w);
      return NULL;
    }
    if (stat(w->dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
      sc_error_set(err, "frames: '%s' is not a directory", w->dir);
      destroy(w);
      return NULL;
    }
  }
  w->def.frames_dir = w->dir;
  if (def->video_path && !(w->packed = malloc(w->frame_bytes))) {
    sc_error_set(err, "frames: out of memory for a %d x %d frame",
                 def->width, def->height);
    destroy(w);
    return NULL;
  }
  if (def->video_path && !start_ffmpeg(w, err)) {
    destroy(w);
    return NULL;
  }
  // The worker writes to the ffmpeg pipe: with SIGPIPE blocked there, a
  // reader that went away is an EPIPE error rather than the end of the
  // process. The mask is inherited by the new thread.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  int rc = pthread_create(&w->worker, NULL, worker_main, w);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (rc != 0) {
    sc_error_set(err, "frames: cannot start the worker thread: %s",
                 strerror(rc));
    scError ignored;
    stop_ffmpeg(w, &ignored);
    destroy(w);
    return NULL;
  }
  w->worker_started = true;
  return w;
}

unsigned char *sc_frame_writer_slot(scFrameWriter *w, scError *err) {
  pthread_mutex_lock(&w->mu);
  while (w->queued == w->nslot && !w->failed)
    pthread_cond_wait(&w->not_full, &w->mu);
  if (w->failed) {
    if (err)
      *err = w->err;
    pthread_mutex_unlock(&w->mu);
    return NULL;
  }
  int at = (w->head + w->queued) % w->nslot;
  pthread_mutex_unlock(&w->mu);
  // The slot is free: the worker only reads queued slots, and only this
  // (the one pushing) thread adds them.
  return w->slot[at];
}

void sc_frame_writer_queue(scFrameWriter *w) {
  pthread_mutex_lock(&w->mu);
  int at = (w->head + w->queued) % w->nslot;
  w->slot_index[at] = w->def.first_index + w->pushed;
  w->pushed++;
  w->queued++;
  pthread_cond_signal(&w->not_empty);
  pthread_mutex_unlock(&w->mu);
}

size_t sc_frame_writer_stride(const scFrameWriter *w) { return w->stride; }

bool sc_frame_writer_push(scFrameWriter *w, const unsigned char *rgb,
                          scError *err) {
  unsigned char *slot = sc_frame_writer_slot(w, err);
  if (!slot)
    return false;
  size_t row = (size_t)w->def.width * 3;
  copy_rows(slot, w->stride, rgb, row, w->def.height, row);
  sc_frame_writer_queue(w);
  return true;
}

bool sc_frame_writer_close(scFrameWriter *w, scError *err) {
  if (!w)
    return true;
  pthread_mutex_lock(&w->mu);
  w->closing = true;
  pthread_cond_broadcast(&w->not_empty);
  pthread_mutex_unlock(&w->mu);
  if (w->worker_started)
    pthread_join(w->worker, NULL);
  scError e = {{0}};
  bool video_ok = stop_ffmpeg(w, &e);
  bool ok = !w->failed && video_ok;
  if (err && !ok)
    *err = w->failed ? w->err : e;
  destroy(w);
  return ok;
}
