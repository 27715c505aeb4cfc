"""Acting ahead of the model parser (`run --parser llm --parse-batch K`): the agent reads up to K
observations in one request instead of one request each.

While the plan runs as the rules predict, the next action needs no parse: its affordance comes from
the env (`info["success"]`) and its state is the one the rules predicted. So the agent takes the
predicted state as provisional and acts on, until an action fails, a task is announced, the episode
ends, the plan or the step budget runs out, the prediction reaches the goal, or K steps are waiting.
Then one request reads them all, and each transition is judged on the states the model read, as
`act` would have judged it. In a world the rules predict this changes nothing but the requests; where
they do not, the agent notices up to K−1 steps later than it would have.
"""

from __future__ import annotations

from nesyc_cli.agent.agent import Agent, EpisodeState, Transition, _predict, split_task


def act_ahead(agent: Agent, env, episode: EpisodeState, batch: int, read_steps) -> list[Transition]:
    """Execute up to `batch` plan steps and read their observations in one request."""
    state, pending = episode.state, []
    while True:
        action = episode.plan.pop(0)
        command = agent.templates.render_action(action) or action
        expected = _predict(agent.rules, state, episode.statics, action)[1]
        observation, _reward, terminated, truncated, episode.info = env.step(command)
        success, announced = bool(episode.info.get("success", True)), split_task(observation)[1]
        pending.append((action, command, success, observation, announced, terminated or truncated))
        state = expected
        if (
            not success
            or announced
            or terminated
            or truncated
            or not episode.plan
            or len(pending) >= batch
            or len(episode.steps) + len(pending) >= agent.config.max_steps
            or (bool(episode.goal) and set(episode.goal) <= expected)
        ):
            break
    read = read_steps(episode.state, episode.statics, [(p[1], split_task(p[3])[0]) for p in pending])
    out, before, known = [], episode.state, episode.statics
    for (action, command, success, observation, announced, ended), (after, statics) in zip(
        pending, read, strict=True
    ):
        admitted, expected = _predict(agent.rules, before, known, action)
        transition = Transition(
            action, command, admitted, expected, success, observation, after, announced, ended
        )
        transition.statics = statics
        out.append(transition)
        before, known = after, statics
    return out
