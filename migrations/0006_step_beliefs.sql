-- 0006: the belief after each session step, kept with the step so the history can be read back
-- as it was (the console's timeline shows the belief at the step it is scrubbed to). Never edit
-- once landed; add a new numbered file instead.
--
-- Steps stored before this migration have no belief (NULL); their belief is not recoverable
-- without replaying the filter, which the API does not do for a past step.
ALTER TABLE session_steps ADD COLUMN belief BLOB;                -- postcard of [(state bytes, weight)], as sessions.belief
