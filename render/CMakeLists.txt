# vrths_render: placeholder until its issue lands (see README).
