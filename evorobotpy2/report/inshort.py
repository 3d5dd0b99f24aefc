"""The page's "In short": a few plain sentences, figure by figure, of what this project
finds about OpenAI-ES against PPO, generated from the claims' primary answers
(:func:`~evorobotpy2.report.claims.evaluate`), so that they follow the archive.

Each headline claim has its finding in words (:data:`FINDINGS`): what the page says when
the claim's answer is yes, and when it is no; an inconclusive or not testable claim is
said as "could not tell", with its reason's first words.
"""

from __future__ import annotations

from .claims import Row, evaluate

# (heading, ((claim, said when yes, said when no), ...))
FINDINGS: tuple[tuple[str, tuple[tuple[str, str, str], ...]], ...] = (
    (
        "Action noise (figure 2)",
        (
            (
                "A diagonal gaussian policy is worse than a deterministic one, Walker2D",
                "evolved action noise (a diagonal gaussian policy) makes OpenAI-ES worse on "
                "Walker2D",
                "evolved action noise does not make OpenAI-ES worse on Walker2D",
            ),
            (
                "A diagonal gaussian policy is worse than a deterministic one, Hopper",
                "evolved action noise makes OpenAI-ES worse on Hopper",
                "evolved action noise does not make OpenAI-ES worse on Hopper",
            ),
            (
                "Small action noise (0.01) beats a deterministic policy, Hopper",
                "small action noise helps OpenAI-ES on Hopper",
                "small action noise does not help OpenAI-ES on Hopper",
            ),
        ),
    ),
    (
        "The upright incentive (figures 3-4)",
        (
            (
                "OpenAI-ES fails with the incentive (travels less far), Hopper",
                "the incentive makes OpenAI-ES travel less far on Hopper",
                "the incentive does not make OpenAI-ES travel less far on Hopper",
            ),
            (
                "OpenAI-ES fails with the incentive (travels less far), Walker2D",
                "the incentive makes OpenAI-ES travel less far on Walker2D",
                "the incentive does not make OpenAI-ES travel less far on Walker2D",
            ),
            (
                "With the incentive, OpenAI-ES agents stand still, Hopper",
                "with it, OpenAI-ES's Hopper agents stand still",
                "with it, OpenAI-ES's Hopper agents do not stand still",
            ),
            (
                "OpenAI-ES walks without the incentive, Hopper",
                "without it OpenAI-ES's Hopper agents walk",
                "without it OpenAI-ES's Hopper agents do not walk",
            ),
            (
                "PPO agents fall without the incentive, Hopper",
                "PPO's Hopper agents fall without it",
                "PPO's Hopper agents do not fall without it",
            ),
        ),
    ),
    (
        "OpenAI-ES against PPO, head to head",
        (
            (
                "PPO outscores OpenAI-ES on the standard Slime Volley",
                "PPO's agents outscore OpenAI-ES's on the standard Slime Volley",
                "OpenAI-ES's agents outscore PPO's on the standard Slime Volley",
            ),
            (
                "PPO outscores OpenAI-ES on the symmetrical Slime Volley",
                "PPO's agents outscore OpenAI-ES's on the symmetrical Slime Volley",
                "OpenAI-ES's agents outscore PPO's on the symmetrical Slime Volley",
            ),
            (
                "With the incentive, PPO travels farther than OpenAI-ES, Walker2D",
                "with the incentive PPO travels farther than OpenAI-ES on Walker2D",
                "with the incentive OpenAI-ES travels farther than PPO on Walker2D",
            ),
            (
                "With the incentive, PPO travels farther than OpenAI-ES, Hopper",
                "with the incentive PPO travels farther than OpenAI-ES on Hopper",
                "with the incentive OpenAI-ES travels farther than PPO on Hopper",
            ),
            (
                "Without the incentive, OpenAI-ES walks where PPO cannot (travels farther), Hopper",
                "without it OpenAI-ES travels farther than PPO on Hopper",
                "without it PPO travels farther than OpenAI-ES on Hopper",
            ),
            (
                "Neither algorithm is generally superior (each is ahead in some head-to-head)",
                "each algorithm is ahead somewhere",
                "one algorithm is ahead in every head-to-head",
            ),
        ),
    ),
    (
        "Environmental variation (figures 5-6)",
        (
            (
                "Super-symmetric OpenAI-ES beats standard on the symmetrical game",
                "super-symmetric OpenAI-ES beats the standard one on the symmetrical game",
                "super-symmetric OpenAI-ES does not beat the standard one",
            ),
            (
                "Standard OpenAI-ES fails the standard game",
                "standard OpenAI-ES fails the standard game (its agents lose most points)",
                "standard OpenAI-ES does not fail the standard game",
            ),
            (
                "Standard OpenAI-ES solves the symmetrical Slime Volley",
                "standard OpenAI-ES solves the symmetrical game",
                "standard OpenAI-ES does not solve the symmetrical game (its agents lose most "
                "points)",
            ),
        ),
    ),
    (
        "Computation and samples (section 2)",
        (
            (
                "OpenAI-ES costs less computation per step than PPO, TD3, SAC",
                "OpenAI-ES costs less computation per step than PPO, TD3 and SAC",
                "OpenAI-ES does not cost less computation per step",
            ),
            (
                "OpenAI-ES needs more environment steps",
                "OpenAI-ES needs more environment steps than PPO",
                "OpenAI-ES needs fewer environment steps than PPO",
            ),
        ),
    ),
)


def _could_not_tell(row: Row) -> str:
    reason = row.answer.reason.split(";")[0].split(": ", 1)[-1]
    claim = row.claim.claim
    keep = any(ch.isupper() for ch in claim.split()[0][1:])  # a name: OpenAI-ES, PPO
    title = claim if keep else claim[0].lower() + claim[1:]
    return f"{title} ({reason})" if reason else title


def sentences(data: str) -> str:
    """One short paragraph per heading: what was found, then what could not be told."""
    rows = {r.claim.claim: r for r in evaluate(data)}
    out = []
    for heading, findings in FINDINGS:
        found, unknown, absent = [], [], 0
        for claim, yes, no in findings:
            row = rows[claim]
            if row.answer.word == "yes":
                found.append(yes)
            elif row.answer.word == "no":
                found.append(no)
            elif row.answer.word == "not run":
                absent += 1
            else:
                unknown.append(_could_not_tell(row))
        parts = []
        if found:
            said = "; ".join(found)
            parts.append(said[0].upper() + said[1:] + ".")
        if unknown:
            parts.append("Could not tell: " + "; ".join(unknown) + ".")
        if absent:
            parts.append(f"{absent} not run here.")
        out.append(f"- **{heading}.** " + " ".join(parts))
    return "\n".join(out)
