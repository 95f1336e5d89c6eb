# vrths_bridge: placeholder until its issue lands (see README).
