"""Imports the installed package (not the build tree's) and steps a robot: the extension loads
and finds the installed models without MIXME_MODELS."""
import os
import sys

import mixme

prefix = sys.argv[1]
assert mixme.__file__.startswith(prefix), mixme.__file__
assert os.environ["MIXME_MODELS"].startswith(prefix), os.environ["MIXME_MODELS"]
env = mixme.make_env("hopper", episode_length=5)
obs, _ = env.reset(seed=1)
env.step({a: env.action_space(a).sample() for a in env.agents})
print("python import ok:", mixme.__file__)
