-- no-transaction
-- (issue 32) Nothing stored is lost to a delete the owner did not ask for. The references from
-- one resource a user can delete on its own to another become ON DELETE RESTRICT: a learning
-- run's dataset, a model set's learning run, and the datasets and learning runs an experiment
-- made. A delete of something still referred to now fails in the database itself, so a bug in a
-- route cannot delete silently either; the routes answer 409 naming the referrers, or delete
-- exactly them when asked (`?cascade=true`). What is part of its owner still goes with it (a
-- dataset's episodes, a run's kinds, nodes, exchanges and work item, a session's steps, an
-- experiment's own rows).
--
-- SQLite changes a foreign key only by rebuilding the table (its "generalized ALTER TABLE
-- procedure"): foreign keys off (outside a transaction, hence `no-transaction` above), each table
-- made again with the same columns in the same order, its rows copied, the old one dropped and
-- the new one renamed into place, its indexes made again, the keys checked, then on again.
-- With the keys on, dropping the old table would first delete its rows and cascade to the
-- tables that refer to it.
PRAGMA foreign_keys = OFF;
BEGIN IMMEDIATE;

CREATE TABLE learning_runs_new (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE RESTRICT,
    episodes    INTEGER NOT NULL,               -- the dataset's first N episodes are this run's data
    domain      TEXT NOT NULL,
    kinds       TEXT NOT NULL,                  -- JSON array of kind names
    proposer    TEXT NOT NULL,                  -- 'openai', 'scripted', 'replay', 'tabular'
    proposer_label TEXT NOT NULL,               -- as shown, e.g. 'hand-written (scripted)'
    settings    TEXT NOT NULL,                  -- JSON: budget, smoothing, seed, script or replayed run
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    error       TEXT,                           -- why it failed or stopped, for people
    model_set_id TEXT,                          -- set when it succeeded
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    updated_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
INSERT INTO learning_runs_new SELECT * FROM learning_runs;
DROP TABLE learning_runs;
ALTER TABLE learning_runs_new RENAME TO learning_runs;
CREATE INDEX learning_runs_user ON learning_runs(user_id);
CREATE INDEX learning_runs_state ON learning_runs(state);
CREATE INDEX learning_runs_dataset ON learning_runs(dataset_id);

CREATE TABLE model_sets_new (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    run_id      TEXT UNIQUE REFERENCES learning_runs(id) ON DELETE RESTRICT,
    domain      TEXT NOT NULL,
    programs    TEXT NOT NULL,                  -- JSON object: kind -> {sequence, source, coverage, train_coverage, test_coverage}
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
INSERT INTO model_sets_new SELECT * FROM model_sets;
DROP TABLE model_sets;
ALTER TABLE model_sets_new RENAME TO model_sets;
CREATE INDEX model_sets_user ON model_sets(user_id);

CREATE TABLE experiment_datasets_new (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    role        TEXT NOT NULL,                  -- 'demos', 'ours' (demos + its episodes), 'ours-online' (its episodes)
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE RESTRICT,
    PRIMARY KEY (experiment_id, domain, seed, role)
);
INSERT INTO experiment_datasets_new SELECT * FROM experiment_datasets;
DROP TABLE experiment_datasets;
ALTER TABLE experiment_datasets_new RENAME TO experiment_datasets;
CREATE INDEX experiment_datasets_dataset ON experiment_datasets(dataset_id);

CREATE TABLE experiment_runs_new (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    role        TEXT NOT NULL,                  -- 'offline', 'tabular', 'ours', 'ours-online'
    after       INTEGER NOT NULL,               -- -1 for a run made before the first episode
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE RESTRICT,
    wall_ms     INTEGER NOT NULL DEFAULT 0,     -- wall time spent learning it, building included
    PRIMARY KEY (experiment_id, domain, seed, role, after)
);
INSERT INTO experiment_runs_new SELECT * FROM experiment_runs;
DROP TABLE experiment_runs;
ALTER TABLE experiment_runs_new RENAME TO experiment_runs;
CREATE INDEX experiment_runs_run ON experiment_runs(run_id);

-- What a delete asks for "who refers to this?" without reading every row.
CREATE INDEX programs_dataset ON programs(dataset_id);
CREATE INDEX sessions_models ON sessions(models);
CREATE INDEX experiment_episodes_model_set ON experiment_episodes(model_set_id);

COMMIT;
PRAGMA foreign_keys = ON;
