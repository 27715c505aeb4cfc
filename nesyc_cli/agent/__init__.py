"""The continual agent (paper Algorithm 2): its episode steps in agent.py, runs over seeds in runner.py."""
