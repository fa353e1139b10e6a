/* A team of threads that run one function together: the caller is member 0
 * and T - 1 worker threads, made once, are the others. anet_team_run hands
 * every member the same function with its index and returns when all have
 * finished it: a fork and a join, without making threads each time.
 *
 * Between runs the workers spin for a short while (a step's serial work
 * between two force evaluations is a few microseconds) and then sleep on a
 * condition variable, so an idle team costs no CPU. One team serves one
 * caller thread at a time.
 */
#ifndef ANET_TEAM_H
#define ANET_TEAM_H

typedef struct anet_team anet_team;

/* What each member runs: index 0 .. n - 1 of n members. */
typedef void (*anet_team_fn)(void *ctx, int index, int n);

/* A team of n >= 1 members (n - 1 threads made). NULL if the threads or
 * their memory cannot be had. */
anet_team *anet_team_alloc(int n);

/* Stops and joins the workers; NULL is a no-op. */
void anet_team_free(anet_team *t);

/* The team's members (1 for NULL). */
int anet_team_size(const anet_team *t);

/* fn(ctx, i, n) on every member i, the caller being member 0; returns once
 * every member has returned. With t NULL or of one member, fn(ctx, 0, 1). */
void anet_team_run(anet_team *t, anet_team_fn fn, void *ctx);

/* The processors this process may run on (sched_getaffinity), >= 1. */
int anet_cpus_available(void);

#endif
