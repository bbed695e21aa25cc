"""The classifier's grounding: a command to a level and a goal, the goal bound to the objects of a world.

Dissertation 4.3 (Arumugam et al., RSS 2017): the classifier picks a level
of the AMDP hierarchy and a lifted reward function; binding it to the
current OO-MDP state gives the grounded goal the planner at that level
solves. The result's task spec is the *lifted* :class:`GoalSpec` at the
predicted level, so it transfers to whatever world the planner is in (the
planner binds it there with :func:`groundplan.planning.domains.cleanup_binding.bind_goal`). Any text gets an
answer: unknown words, empty or garbage commands come back with their
probability and an ``unsure`` flag rather than an error, and a goal that fits
no object or several is reported, not guessed.
"""

from __future__ import annotations

from ..planning.oomdp import OOState
from ..planning.task_spec import GoalSpec, parse_reward_function
from .dataset import corpus_world
from ..planning.domains.cleanup_binding import BindingError, bind
from .result import DEFAULT_THRESHOLD, GoalGrounding


def ground_command(model, text: str, world: OOState | None = None,
                   threshold: float = DEFAULT_THRESHOLD) -> GoalGrounding:
    """Ground ``text`` with a trained classifier, binding the goal in ``world`` (the corpus's world by default)."""
    world = corpus_world() if world is None else world
    prediction = model.predict([text])[0]
    spec = GoalSpec(parse_reward_function(prediction.lifted, grounded=False), prediction.level)
    try:
        grounded, error = str(bind(spec.goal, world)), None
    except BindingError as err:
        grounded, error = None, str(err)
    return GoalGrounding(text, spec, prediction.probability, prediction.known_words, threshold, prediction.level,
                         prediction.level_probability, prediction.lifted, grounded, error)
