# The sim's own ranges (components/sim/component.cpp): the episodes of README's table.
# The other files here are the variations each reposer is also reported on (wide.yaml
# is all of them at once); pick one with --launch-arg variation:=NAME.
{}
