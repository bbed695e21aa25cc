"""The crowd-language rates the LTL generator's defaults use, measured on the real RSS 2017 commands.

Measured by ``groundplan ltl-corpus --rates datasets/cleanup-rss2017-ltl``
(:func:`.crowd_rates.measure_rates` on the 2607 crowd commands of the derived
RSS 2017 LTL corpus, the MiniLM tokenizer's whole words as the dictionary);
a test checks that the command still gives these figures. Only rates are
kept here, never the corpus's sentences.
"""

from __future__ import annotations

from .crowd_rates import CrowdRates

RSS2017_RATES = CrowdRates(
    commands=2607, mean_words=18.01, median_words=15.0,
    length_bins=(("1-5", 0.1561), ("6-10", 0.1546), ("11-15", 0.1968), ("16-20", 0.1649), ("21-30", 0.186),
                 ("31+", 0.1415)),
    out_of_dictionary=0.0014, commands_with_typo=0.0211,
    typo_kinds=(("join", 0.3182), ("insert", 0.2424), ("other", 0.1515), ("drop", 0.1212), ("substitute", 0.0758),
                ("double", 0.0606), ("swap", 0.0303)),
    polite=0.0115, multi_sentence=0.0173, comma=0.2455, room_named_twice=0.1412, room_without_article=0.2299,
    missing_preposition=0.0079, route_only=0.3376, object_without_room=0.1101,door=0.3506, screen_directions=0.694, counted_directions=0.3663,
    directions_per_route=5.3, turns=0.0338,
    colour_words=(("blue", (("blue", 0.8196), ("purple", 0.1804))), ("green", (("green", 1.0),)),
                  ("red", (("red", 0.7244), ("pink", 0.2576), ("orange", 0.018)))),
    object_words=(("chair", 0.7627), ("object", 0.1568), ("backpack", 0.0155), ("dog", 0.0149), ("thing", 0.0143),
                  ("toy", 0.0105), ("item", 0.0093), ("bag", 0.0081), ("puppy", 0.0037), ("box", 0.0025),
                  ("duck", 0.0012), ("doll", 0.0006)),
    coloured_object=0.1326,
)
