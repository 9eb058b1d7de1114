"""Short multi-sentence stories, each with what a viewer must see in it: who faces whom while
doing what, who gives what to whom. tests/stories/test_stories.py composes each with the real
`studio compose` (speech synthesised) and `studio direct`, and checks the scene from the pose;
docs/composer.md shows contact sheets of three of them (tools/contact_sheet.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Facing:
    """While `who`'s clip `what` plays (a library animation, or the start of a line of speech),
    `who`'s head faces `whom`."""

    who: str
    what: str
    whom: str


@dataclass(frozen=True)
class Story:
    name: str
    text: str
    facing: tuple[Facing, ...] = ()
    gives: tuple[tuple[str, str], ...] = ()
    """(giver, receiver): the prop of each give ends in the receiver's hand."""
    sitters: tuple[str, ...] = ()
    """Characters who sit at some point (and must be on their seats)."""
    props: dict[str, str] = field(default_factory=dict)


STORIES = (
    Story(
        "kitchen",
        "Anna walked into the kitchen and sat down on the chair. Tom came in. He waved at her"
        ' and smiled. "Good morning, Anna!" he said cheerfully. She looked at him angrily and'
        ' said "You ate my cake!" Tom was afraid. He ran to the door and left the room.'
        " Anna laughed.",
        facing=(
            Facing("tom", "wave", "anna"),
            Facing("tom", "Good morning, Anna!", "anna"),
            Facing("anna", "look", "tom"),
            Facing("anna", "You ate my cake!", "tom"),
        ),
        sitters=("anna",),
    ),
    Story(
        "the_cup",
        "John walked to the table and picked up the cup. Mary came in. He gave her the cup."
        " She drank and smiled.",
        gives=(("john", "mary"),),
        facing=(Facing("john", "give", "mary"),),
    ),
    Story(
        "at_the_table",
        'Peter and Sue sat at the table. Peter said "Pass me the salt, please." Sue smiled'
        ' and nodded. "Here you are," she said.',
        facing=(
            Facing("peter", "Pass me the salt, please.", "sue"),
            Facing("sue", "Here you are", "peter"),
        ),
        sitters=("peter", "sue"),
    ),
    Story(
        "new_names",
        'Omar waved at Priya. She smiled. "Hello Omar!" she said happily. He walked to her'
        " and hugged her.",
        facing=(
            Facing("omar", "wave", "priya"),
            Facing("priya", "Hello Omar!", "omar"),
            Facing("omar", "hug", "priya"),
        ),
    ),
    Story(
        "the_office",
        'Mary walked into the office and sat down. John came in and said "Are you busy?"'
        ' She replied "Not at all." He sat down next to her.',
        facing=(
            Facing("john", "Are you busy?", "mary"),
            Facing("mary", "Not at all.", "john"),
        ),
        sitters=("mary", "john"),
    ),
    Story(
        "the_garden",
        "Kate walked into the garden. Ben ran in and waved at her. She laughed. They walked"
        " to the bench and sat down.",
        facing=(Facing("ben", "wave", "kate"),),
        sitters=("kate", "ben"),
    ),
    Story(
        "comfort",
        'Tom sat down on the chair and sighed. Lucy came in. "What is wrong?" she asked.'
        " He shrugged. He stood up and she hugged him.",
        facing=(Facing("lucy", "What is wrong?", "tom"), Facing("lucy", "hug", "tom")),
        sitters=("tom",),
    ),
    Story(
        "the_classroom",
        "Sam walked into the classroom and sat down. Amy came in. She pointed at him and"
        ' laughed. He frowned. "That is not funny," he said.',
        facing=(Facing("amy", "point", "sam"), Facing("sam", "That is not funny", "amy")),
        sitters=("sam",),
    ),
    Story(
        "the_hall",
        "Jack walked into the hall. Emma came in and he bowed to her. She kissed him. Then"
        " they walked out.",
        facing=(Facing("jack", "bow", "emma"), Facing("emma", "kiss", "jack")),
    ),
    Story(
        "get_up",
        'Lisa lay down on the floor. Paul came in. "Get up!" he shouted. She got up and'
        " cried. He hugged her.",
        facing=(Facing("paul", "Get up!", "lisa"), Facing("paul", "hug", "lisa")),
    ),
    Story(
        "tea",
        'Nancy walked into the kitchen and picked up the cup. George came in. "Is there any'
        ' tea?" he asked. She gave him the cup. He drank.',
        gives=(("nancy", "george"),),
        facing=(
            Facing("george", "Is there any tea?", "nancy"),
            Facing("nancy", "give", "george"),
        ),
    ),
    Story(
        "the_street",
        'Alice walked into the street. Bob ran in and waved at her. "Hi Alice!" he said.'
        ' She turned to him and smiled. "Hello Bob," she answered.',
        facing=(
            Facing("bob", "wave", "alice"),
            Facing("bob", "Hi Alice!", "alice"),
            Facing("alice", "Hello Bob", "bob"),
        ),
    ),
)
