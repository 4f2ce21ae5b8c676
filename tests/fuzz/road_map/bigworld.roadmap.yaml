# Road map of maps/bigworld for the Q-learning marble game (seed section 6.2, figure 14; issue
# #6): one node in each of 17 of the 19 rooms (the two 4 x 5 m offices off the main corridor,
# office_a and office_b, are left out so that the state keeps the seed's 17 x 2^16 size), at a
# free spot near the room's centre (world metres, as tools/mapgen/maps.cpp places the rooms).
# Edges join rooms that share a door, and rooms whose doors are neighbours along the main
# corridor (y 26..29) or the south corridor (x 40..43). Worth: 5 low, 10 normal, 15 high
# chance of marbles (seed 6.3); the remote rooms are worth the most, so the best route is a
# trade-off and not just the nearest room next.
start: entrance_hall
nodes:
  - {id: entrance_hall, x: 75.0, y: 27.5, worth: 10}
  - {id: archive, x: 76.5, y: 10.0, worth: 5}
  - {id: gallery, x: 76.5, y: 50.0, worth: 15}
  - {id: open_plan, x: 56.0, y: 39.0, worth: 10}
  - {id: meeting, x: 63.5, y: 19.0, worth: 5}
  - {id: gym, x: 50.5, y: 22.0, worth: 10}
  - {id: kitchen, x: 63.5, y: 6.0, worth: 15}
  - {id: cafeteria, x: 53.0, y: 6.0, worth: 10}
  - {id: workshop, x: 34.0, y: 7.0, worth: 5}
  - {id: studio, x: 33.5, y: 35.5, worth: 10}
  - {id: computer_lab, x: 20.5, y: 35.5, worth: 10}
  - {id: lab, x: 21.5, y: 19.0, worth: 5}
  - {id: seminar, x: 21.5, y: 6.0, worth: 10}
  - {id: lecture_hall, x: 7.5, y: 8.5, worth: 15}
  - {id: library, x: 7.5, y: 22.0, worth: 10}
  - {id: conference, x: 7.0, y: 35.0, worth: 5}
  - {id: reading_room, x: 7.0, y: 48.5, worth: 15}
edges:
  # through a door
  - [entrance_hall, archive]
  - [entrance_hall, gallery]
  - [entrance_hall, open_plan]
  - [cafeteria, kitchen]
  - [seminar, lecture_hall]
  - [seminar, lab]
  - [seminar, workshop]
  - [lab, library]
  - [computer_lab, studio]
  - [conference, reading_room]
  # along the main corridor, between neighbouring doors
  - [entrance_hall, meeting]
  - [meeting, open_plan]
  - [meeting, gym]
  - [gym, open_plan]
  - [open_plan, studio]
  - [studio, lab]
  - [lab, computer_lab]
  - [lab, conference]
  - [computer_lab, conference]
  - [library, conference]
  # along the south corridor (and up it to the main corridor)
  - [workshop, cafeteria]
  - [workshop, gym]
  - [cafeteria, gym]
  - [workshop, studio]
