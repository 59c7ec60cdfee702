# Tasks, constraints, paths and scenario files (added by the QP solver issue).
