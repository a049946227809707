-- 0002 (SQLite's 0010): an experiment's cells, and learning runs, as work that processes claim: worker processes
-- and servers take one item at a time under a lease on the database's clock, renewed by a
-- heartbeat. An item whose lease ran out is claimed again with the next attempt number; every
-- write of an attempt carries that number and a superseded attempt's writes are refused.
CREATE TABLE work_items (
    id          TEXT PRIMARY KEY,               -- experiment / domain / seed / methods, or run/RUN
    -- The job it belongs to: an experiment (the item is some of its cells) or a learning run
    -- (the item is the whole run), one of the two.
    experiment_id TEXT REFERENCES experiments(id) ON DELETE CASCADE,
    run_id      TEXT REFERENCES learning_runs(id) ON DELETE CASCADE,
    position    BIGINT NOT NULL,                -- the order an experiment's items are claimed in
    domain      TEXT NOT NULL,
    seed        BIGINT NOT NULL,
    methods     TEXT NOT NULL,                  -- comma-separated: the cells (domain, method, seed) it plays; '' for a run
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled, budget_exhausted
    attempt     BIGINT NOT NULL DEFAULT 0,      -- claims so far; the current attempt's writes carry it
    worker      TEXT,                           -- who holds (or last held) the lease
    lease_until TEXT,                           -- the lease's end, on the database's clock
    renewals    BIGINT NOT NULL DEFAULT 0,      -- heartbeats that renewed a lease
    deaths      BIGINT NOT NULL DEFAULT 0,      -- attempts whose lease ran out (the worker died or stalled)
    refused     BIGINT NOT NULL DEFAULT 0,      -- writes of superseded attempts refused
    error       TEXT,
    updated_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    CHECK ((experiment_id IS NULL) != (run_id IS NULL))
);
CREATE INDEX work_items_experiment ON work_items(experiment_id, position);
CREATE INDEX work_items_state ON work_items(state, lease_until);
CREATE INDEX work_items_run ON work_items(run_id);
