F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F R
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F chair_in_blue
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F & chair_in_blue F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F C
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F chair_in_green
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
F & chair_in_green F B
