-- 0014: the fit that made a learning node's numbers (issue 35), in a run with `fit`: its draw
-- sites with their old and new values, EM's iterations and the log-likelihoods before and
-- after, as JSON (`app::fit::FitReport`). NULL for a node that was not fitted (every node of a
-- run without `fit`, and every row stored before this migration).
ALTER TABLE learning_nodes ADD COLUMN fit TEXT;
