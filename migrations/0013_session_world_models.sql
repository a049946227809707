-- 0013: the model set a session's simulated world runs (issue 34). A session's world was
-- always the domain's oracle; now it may be one of the user's model sets, so that a learned
-- simulator can be stepped like the real thing. NULL is the oracle (every session before
-- this one), else the model set's id.
ALTER TABLE sessions ADD COLUMN world_models TEXT;
