-- 0005 (SQLite's 0013): the model set a session's simulated world runs (issue 34). NULL is the
-- domain's oracle (every session before this one), else the id of one of the user's model sets.
ALTER TABLE sessions ADD COLUMN world_models TEXT;
