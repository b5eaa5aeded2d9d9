"""dm_control tasks of the thesis and their Gymnasium adapter."""
