-- (issue 32) Nothing stored is lost to a delete the owner did not ask for. The references from
-- one resource a user can delete on its own to another become ON DELETE RESTRICT: a learning
-- run's dataset, a model set's learning run, and the datasets and learning runs an experiment
-- made. A delete of something still referred to now fails in the database itself, so a bug in a
-- route cannot delete silently either; the routes answer 409 naming the referrers, or delete
-- exactly them when asked (`?cascade=true`). What is part of its owner still goes with it (a
-- dataset's episodes, a run's kinds, nodes, exchanges and work item, a session's steps, an
-- experiment's own rows).
--
-- SQLite keeps a table's foreign keys only in the text of its CREATE TABLE, and a key's ON
-- DELETE action changes nothing stored on disk, so the text is edited in place: SQLite's own
-- procedure for such changes (writable_schema, then the schema re-read). Rebuilding the tables
-- is not possible here: migrations run in a transaction, where foreign keys cannot be turned
-- off, and with them on, dropping the old copy of a table would cascade to the tables that
-- refer to it. The edit is checked: the migration fails unless all four keys changed.
PRAGMA writable_schema = ON;
UPDATE sqlite_schema SET sql = replace(sql,
    'dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE',
    'dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE RESTRICT')
    WHERE type = 'table' AND name IN ('learning_runs', 'experiment_datasets');
UPDATE sqlite_schema SET sql = replace(sql,
    'REFERENCES learning_runs(id) ON DELETE CASCADE',
    'REFERENCES learning_runs(id) ON DELETE RESTRICT')
    WHERE type = 'table' AND name IN ('model_sets', 'experiment_runs');
PRAGMA writable_schema = RESET;
CREATE TEMP TABLE restricted_keys (changed INTEGER CHECK (changed = 4));
INSERT INTO restricted_keys SELECT COUNT(*) FROM sqlite_schema
    WHERE type = 'table'
    AND ((name IN ('learning_runs', 'experiment_datasets')
          AND sql LIKE '%REFERENCES datasets(id) ON DELETE RESTRICT%')
      OR (name IN ('model_sets', 'experiment_runs')
          AND sql LIKE '%REFERENCES learning_runs(id) ON DELETE RESTRICT%'));
DROP TABLE restricted_keys;

-- What a delete asks for "who refers to this?" without reading every row.
CREATE INDEX learning_runs_dataset ON learning_runs(dataset_id);
CREATE INDEX experiment_datasets_dataset ON experiment_datasets(dataset_id);
CREATE INDEX experiment_runs_run ON experiment_runs(run_id);
CREATE INDEX programs_dataset ON programs(dataset_id);
CREATE INDEX sessions_models ON sessions(models);
CREATE INDEX experiment_episodes_model_set ON experiment_episodes(model_set_id);
