F binned_red
F binned_green
F binned_blue
F binned_yellow
F & binned_red F binned_blue
F & binned_green F binned_yellow
F & binned_blue F binned_red
F & binned_yellow F binned_green
& F binned_red G ! binned_blue
& F binned_green G ! binned_yellow
& F binned_blue G ! binned_red
& F binned_yellow G ! binned_green
U ! binned_blue binned_red
U ! binned_green binned_yellow
U ! binned_red binned_blue
U ! binned_yellow binned_green
F & binned_red F & binned_green F binned_blue
F & binned_yellow F & binned_blue F binned_red
F & binned_green F & binned_red F binned_yellow
F binned_red
F & binned_blue F binned_red
& F binned_yellow G ! binned_green
F binned_green
U ! binned_red binned_yellow
