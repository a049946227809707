-- 0004 (SQLite's 0012): nothing stored is lost to a delete the owner did not ask for. The
-- references from one resource a user can delete on its own to another become ON DELETE
-- RESTRICT: a learning run's dataset, a model set's learning run, and the datasets and learning
-- runs an experiment made. A delete of something still referred to fails in the database itself;
-- the routes answer 409 naming the referrers, or delete exactly them when asked
-- (`?cascade=true`). What is part of its owner still goes with it (a dataset's episodes, a run's
-- kinds, nodes, exchanges and work item, a session's steps, an experiment's own rows).
ALTER TABLE learning_runs DROP CONSTRAINT learning_runs_dataset_id_fkey,
    ADD CONSTRAINT learning_runs_dataset_id_fkey
        FOREIGN KEY (dataset_id) REFERENCES datasets(id) ON DELETE RESTRICT;
ALTER TABLE model_sets DROP CONSTRAINT model_sets_run_id_fkey,
    ADD CONSTRAINT model_sets_run_id_fkey
        FOREIGN KEY (run_id) REFERENCES learning_runs(id) ON DELETE RESTRICT;
ALTER TABLE experiment_datasets DROP CONSTRAINT experiment_datasets_dataset_id_fkey,
    ADD CONSTRAINT experiment_datasets_dataset_id_fkey
        FOREIGN KEY (dataset_id) REFERENCES datasets(id) ON DELETE RESTRICT;
ALTER TABLE experiment_runs DROP CONSTRAINT experiment_runs_run_id_fkey,
    ADD CONSTRAINT experiment_runs_run_id_fkey
        FOREIGN KEY (run_id) REFERENCES learning_runs(id) ON DELETE RESTRICT;

-- What a delete asks for "who refers to this?" without reading every row.
CREATE INDEX learning_runs_dataset ON learning_runs(dataset_id);
CREATE INDEX experiment_datasets_dataset ON experiment_datasets(dataset_id);
CREATE INDEX experiment_runs_run ON experiment_runs(run_id);
CREATE INDEX programs_dataset ON programs(dataset_id);
CREATE INDEX sessions_models ON sessions(models);
CREATE INDEX experiment_episodes_model_set ON experiment_episodes(model_set_id);
