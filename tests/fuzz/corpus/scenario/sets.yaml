#set run.seed=4
#set mission.waypoints=[[0,0,10],[100,0,10]]
#set guidance.cruise_speed=5ft/s
extends: base.yaml
