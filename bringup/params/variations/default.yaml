# The sim's own ranges (components/sim/component.cpp): the episodes of README's table.
# The other files here are the variations each reposer is also reported on; pick one
# with --launch-arg variation:=NAME.
{}
