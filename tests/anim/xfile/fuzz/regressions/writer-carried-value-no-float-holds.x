xof 0302txt 0064

template Pair { <01020304-0506-0708-090a-0b0c0d0e0f10> DWORD n; array FLOAT v[n]; STRING s; }
template Holder { <a1a2a3a4-b1b2-c1c2-d1d2-e1e2e3e4e5e6> DWORD k; array Pair p[k]; [Pair <01020304-0506-0708-090a-0b0c0d0e0f10>] }
template Open { <aaaaaaaa-bbbb-cccc-dddd-eeeeeeeeeeee> WORD w; SWORD swTextureFilename; SDWORD sd; UCHAR u; CHAR c; DOUBLE d; [...] }
template Header { <3D82AB43-62DA-11cf-AB39-0020AF71E433> WORD major; WORD minor; DWORD flags; }
Header { 1; 0; 1; }
Holder H { 2; 1; 0.5;; "a";, 2; 1.5, 20000000000000000000000000000000000000000000000000.5;; "b";; Pair { 0;; "c"; } }
Open O { 1; -2; -3; 4; 5; 6.25; Holder ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ¿ÿÿÿÿÿÿÿÿÿÿÿÿÿÿ{ 0;; } }
Unknown U { 1 2 3 { nested { } } }
Mesh Top { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; }
