namespace smx::bar {}
