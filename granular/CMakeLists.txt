# granular: issue 4
