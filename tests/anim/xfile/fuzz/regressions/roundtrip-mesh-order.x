xof 0303txt 0032
Frame{Frame{Mesh{1;1;0;0;0}}Mesh{0;0
}}