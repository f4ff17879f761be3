# reposer_mpc's parameters beyond its defaults (exg param list reposer_mpc says them
# all): none. Another file in its place: --launch-arg reposer_mpc_params:=FILE.
{}
