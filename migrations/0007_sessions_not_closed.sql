-- 0007: the sessions of a user that are not closed, indexed by themselves (issue 21). The
-- per-user session cap counts them where a session is inserted, inside its `BEGIN IMMEDIATE`
-- transaction; closed sessions stay as rows, so without this index the count read every
-- session the user ever had while holding the write lock.
CREATE INDEX sessions_user_not_closed ON sessions(user_id) WHERE closed_at IS NULL;
