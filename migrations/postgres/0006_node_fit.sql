-- 0006 (SQLite's 0014): the fit that made a learning node's numbers (issue 35), in a run with
-- `fit`, as JSON text (`app::fit::FitReport`); NULL for a node that was not fitted.
ALTER TABLE learning_nodes ADD COLUMN fit TEXT;
