// A sweep on a Slurm cluster (docs/sweep.md): a job array, one task per
// chunk of points, written to DIR/slurm/submit_K/ (job.sh, tasks.txt, the
// tasks' output task_N.log) and submitted with `sbatch --array`; each task
// runs `sidcar sweep --task N DIR/slurm/submit_K`, that is its points as
// child runs of the same sidcar (sweep_point.h).
#ifndef SIDCAR_CLI_SWEEP_SLURM_H
#define SIDCAR_CLI_SWEEP_SLURM_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sweep_point.h"

// Writes the job for the points todo[0..ntodo) in chunks of `chunk` and
// submits it with sbatch (sbatch_args[0..nargs) before the script). The
// job id in job_id; false with sbatch's message in err.
bool sweep_slurm_submit(const SweepPlan *p, const int *todo, int ntodo,
                        int chunk, char *const *sbatch_args, int nargs,
                        char *job_id, size_t cap, scError *err);

// Waits until the job has left the queue (squeue, every 2 s), printing
// how many of the points have ended; false when *cancel was set.
bool sweep_slurm_wait(const SweepPlan *p, const char *job_id,
                      const int *todo, int ntodo,
                      volatile const int *cancel);

// A task: runs its points (sweep --task N SUBMIT_DIR). Exit status.
int sweep_slurm_task(long task, const char *submit_dir);

#endif
