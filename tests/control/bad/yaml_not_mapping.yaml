- just
- a list
# expect-where: line 1
# expect: must be a YAML mapping
